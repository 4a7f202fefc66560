#include "verve/formats/half.h"

#include <Imath/half.h>

namespace verve::fmt {

float half_to_float(std::uint16_t bits) {
    Imath::half h;
    h.setBits(bits);
    return static_cast<float>(h);
}

bool half_is_finite(std::uint16_t bits) {
    return (bits & 0x7c00) != 0x7c00;
}

}  // namespace verve::fmt
