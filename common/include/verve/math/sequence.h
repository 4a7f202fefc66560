// Quasi-random sequences shared by the integrators (the DFG table, gen_demo_hdr's prefilter
// samples, ltc_fit's quadratures). Deterministic: the same points on every machine and thread
// count, which is what makes the tables reproducible byte for byte. Header-only.
#pragma once

#include <cstdint>

namespace verve::math {

// Van der Corput's radical inverse of i in base 2 (the bits of i mirrored behind the binary
// point), in [0, 1): exact in double (32 bits of mantissa are enough).
constexpr double radical_inverse_2(std::uint32_t i) {
    i = (i << 16u) | (i >> 16u);
    i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
    i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
    i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
    i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
    return static_cast<double>(i) * (1.0 / 4294967296.0);  // / 2^32
}

}  // namespace verve::math
