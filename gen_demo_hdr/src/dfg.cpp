// The stored DFG table, integrated at build time (see dfg.h).
#include "verve/gen_demo_hdr/dfg.h"

namespace verve::ibl {

const std::vector<std::uint16_t>& stored_dfg_texels() {
    static const std::vector<std::uint16_t> texels = {
#include "dfg_table.inc"
    };
    return texels;
}

}  // namespace verve::ibl
