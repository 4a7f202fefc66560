// IEEE 754 binary16 conversions (through Imath, the OpenEXR half type).
#pragma once

#include <Imath/half.h>

#include <cstdint>

namespace verve::fmt {

// Round-to-nearest-even float -> half bits. Values beyond the half range become +-Inf and NaN
// stays NaN: callers that must not store Inf clamp first (see kHalfMax).
// Inline: gen_demo_hdr converts ~1.6 M channels per environment, and the call cost as much as the
// conversion (its software path is a few integer operations).
inline std::uint16_t float_to_half(float value) {
    return Imath::half(value).bits();
}
float half_to_float(std::uint16_t bits);
bool half_is_finite(std::uint16_t bits);

inline constexpr float kHalfMax = 65504.0f;

}  // namespace verve::fmt
