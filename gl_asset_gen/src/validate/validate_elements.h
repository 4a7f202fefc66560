// Typed access to an accessor's elements for the data checks (validate_accessor_data.cpp,
// validate_skin_data.cpp): the component type is a template parameter, so the loops over every
// value of an asset carry no per-value switch on it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {

// Component c of element e, raw (not normalized) and as the shader sees it (normalized).
struct Component {
    double raw = 0, value = 0;
};

// The elements of one accessor with its component type T known at compile time: the checks below
// read every value of the asset, and a per-value switch on the type cost more than the checks.
template <class T>
class Elements {
  public:
    using Type = T;
    explicit Elements(const AccessorView& v) : v_(v) {}
    const AccessorView& view() const { return v_; }

    Component at(std::uint64_t e, std::uint32_t c) const {
        const std::uint8_t* p = v_.data + e * v_.stride;
        p += v_.column_stride != 0 ? (c / v_.rows) * v_.column_stride + (c % v_.rows) * sizeof(T) : c * sizeof(T);
        T x;
        std::memcpy(&x, p, sizeof(T));
        const double raw = static_cast<double>(x);
        return {raw, v_.normalized ? normalize(raw) : raw};
    }

    // The normalized value of a stored integer (glTF 2.0, 3.11: signed ones clamp at -1).
    static double normalize(double raw) {
        if constexpr (std::is_same_v<T, std::int8_t>) return std::max(raw / 127.0, -1.0);
        if constexpr (std::is_same_v<T, std::uint8_t>) return raw / 255.0;
        if constexpr (std::is_same_v<T, std::int16_t>) return std::max(raw / 32767.0, -1.0);
        if constexpr (std::is_same_v<T, std::uint16_t>) return raw / 65535.0;
        return raw;  // 5125 and 5126 are never normalized
    }

  private:
    const AccessorView& v_;
};

// Calls f(Elements<T>) for the accessor's component type (nothing for an unknown one).
template <class F>
void with_elements(const AccessorView& v, F&& f) {
    switch (v.component_type) {
        case 5120: return f(Elements<std::int8_t>(v));
        case 5121: return f(Elements<std::uint8_t>(v));
        case 5122: return f(Elements<std::int16_t>(v));
        case 5123: return f(Elements<std::uint16_t>(v));
        case 5125: return f(Elements<std::uint32_t>(v));
        case 5126: return f(Elements<float>(v));
        default: return;
    }
}

// A number as the messages print it: NaN, Infinity, or enough digits to tell two floats apart
// (9 significant digits round-trip a float), with ".0" on whole numbers as glTF-Validator does.
inline std::string num(double d) {
    if (std::isnan(d)) return "NaN";
    if (std::isinf(d)) return d > 0 ? "Infinity" : "-Infinity";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", d);
    std::string s = buf;
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

}  // namespace verve::gl_asset_gen::validation
