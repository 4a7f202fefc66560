// The runtime's view of the split-sum DFG table: formats/dfg.h defines and integrates it (one
// definition for gen_demo_hdr's stored table and this fallback), here only re-shaped.
#include "verve/runtime/dfg.h"

#include "verve/formats/dfg.h"

namespace verve::runtime {

std::array<float, 2> integrate_dfg(float n_dot_v, float roughness, std::uint32_t samples) {
    const auto e = dfg::integrate(n_dot_v, roughness, samples);
    return {static_cast<float>(e[0]), static_cast<float>(e[1])};
}

std::vector<std::array<float, 2>> make_dfg_table(std::uint32_t size, std::uint32_t samples) {
    const std::vector<float> flat = dfg::table(size, samples);
    std::vector<std::array<float, 2>> table(std::size_t{size} * size);
    for (std::size_t i = 0; i < table.size(); ++i) table[i] = {flat[2 * i], flat[2 * i + 1]};
    return table;
}

}  // namespace verve::runtime
