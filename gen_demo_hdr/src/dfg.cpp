// The stored DFG table, rows in parallel (see dfg.h).
#include "verve/gen_demo_hdr/dfg.h"

#include <tbb/parallel_for.h>

namespace verve::ibl {

std::vector<float> compute_dfg(std::uint32_t size, std::uint32_t samples) {
    std::vector<float> out(std::size_t(size) * size * 2);
    tbb::parallel_for(0u, size, [&](std::uint32_t y) {
        dfg::table_row(size, y, samples, &out[std::size_t(y) * size * 2]);
    });
    return out;
}

}  // namespace verve::ibl
