// vinspect --textures (texture_dump.h).
#include "verve/inspect/texture_dump.h"

#include "verve/formats/texture_codec.h"
#include "verve/formats/vmesh.h"

namespace verve::inspect {

fmt::Result<std::vector<NamedFile>> texture_levels_png(std::span<const std::uint8_t> file) {
    auto mesh = vmesh::read(file);
    if (!mesh) return mesh.error();
    std::vector<NamedFile> out;
    for (std::size_t t = 0; t < mesh->textures.size(); ++t) {
        const vmesh::Texture& tex = mesh->textures[t];
        for (std::size_t l = 0; l < tex.mips.size(); ++l) {
            const std::uint32_t w = std::max(1u, tex.width >> l), h = std::max(1u, tex.height >> l);
            auto png = vmesh::encode_png(tex.mips[l], w, h);
            if (!png) return png.error();
            out.push_back({"t" + std::to_string(t) + "_l" + std::to_string(l) + ".png", std::move(*png)});
        }
    }
    return out;
}

}  // namespace verve::inspect
