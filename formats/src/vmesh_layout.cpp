#include "vmesh_layout.h"

#include <algorithm>

namespace verve::vmesh {

BlobLayout layout_blobs(const std::vector<SubmeshShape>& shapes) {
    BlobLayout out;
    for (const SubmeshShape& s : shapes) {
        if (s.geometry_source >= 0) {  // the source's bytes: nothing stored, its offsets
            const auto k = static_cast<std::size_t>(s.geometry_source);
            out.attribute_offsets.push_back(out.attribute_offsets[k]);
            out.index_offsets.push_back(out.index_offsets[k]);
            continue;
        }
        std::array<std::uint32_t, kAttributeCount> offsets{};
        for (std::size_t a = 0; a < kAttributeCount; ++a) {
            if (!s.present[a]) {
                offsets[a] = kAbsent;
                continue;
            }
            out.vertex_bytes = fmt::align16(out.vertex_bytes);
            offsets[a] = static_cast<std::uint32_t>(out.vertex_bytes);
            out.vertex_bytes += s.stream_bytes[a];
        }
        out.attribute_offsets.push_back(offsets);
        out.index_bytes = fmt::align16(out.index_bytes);
        out.index_offsets.push_back(static_cast<std::uint32_t>(out.index_bytes));
        out.index_bytes += s.index_bytes;
    }
    return out;
}

std::uint64_t layout_mips(std::uint64_t start, std::uint32_t width, std::uint32_t height, std::uint32_t mip_count,
                          std::vector<std::uint64_t>* offsets) {
    std::uint64_t cursor = start;
    for (std::uint32_t l = 0; l < mip_count; ++l) {
        cursor = fmt::align16(cursor);
        if (offsets) offsets->push_back(cursor);
        const std::uint64_t w = std::max(1u, width >> l), h = std::max(1u, height >> l);
        cursor += w * h * 4;
    }
    return cursor;
}

}  // namespace verve::vmesh
