#include "verve/gl_asset_gen/geometry.h"

namespace verve::gl_asset_gen {
namespace {

void gather(std::vector<float>& stream, std::size_t n, const std::vector<std::uint32_t>& remap) {
    if (stream.empty()) return;
    std::vector<float> out(remap.size() * n);
    for (std::size_t j = 0; j < remap.size(); ++j) {
        for (std::size_t k = 0; k < n; ++k) out[j * n + k] = stream[std::size_t{remap[j]} * n + k];
    }
    stream = std::move(out);
}

}  // namespace

void gather_vertices(Geometry& g, const std::vector<std::uint32_t>& remap) {
    gather(g.position, 3, remap);
    gather(g.normal, 3, remap);
    gather(g.tangent, 4, remap);
    gather(g.uv0, 2, remap);
    gather(g.uv1, 2, remap);
    gather(g.color, 4, remap);
    for (auto& t : g.targets) {
        gather(t.position, 3, remap);
        gather(t.normal, 3, remap);
        gather(t.tangent, 3, remap);
    }
    g.vertex_count = static_cast<std::uint32_t>(remap.size());
}

}  // namespace verve::gl_asset_gen
