// Colour-space conversion into linear Rec.709 through OpenColorIO (see colorspace.h).
#include "verve/gen_demo_hdr/colorspace.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "io_loader.h"

namespace verve::ibl {
namespace {

using M3 = std::array<double, 9>;

M3 mul(const M3& a, const M3& b) {
    M3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                r[std::size_t(i * 3 + j)] += a[std::size_t(i * 3 + k)] * b[std::size_t(k * 3 + j)];
    return r;
}

M3 inverse(const M3& m) {
    const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7], i = m[8];
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    return {(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det,
            (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
            (d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det};
}

std::array<double, 3> xy_to_xyz(double x, double y) {
    return {x / y, 1.0, (1.0 - x - y) / y};
}

// RP 177 section 3.3: the columns are the primaries' XYZ scaled so that RGB = 1 maps to white.
M3 rgb_to_xyz(const Chromaticities& c) {
    const auto r = xy_to_xyz(c[0], c[1]), g = xy_to_xyz(c[2], c[3]), b = xy_to_xyz(c[4], c[5]);
    const auto w = xy_to_xyz(c[6], c[7]);
    const M3 p = {r[0], g[0], b[0], r[1], g[1], b[1], r[2], g[2], b[2]};
    const M3 pi = inverse(p);
    double s[3];
    for (int i = 0; i < 3; ++i)
        s[i] = pi[std::size_t(i * 3)] * w[0] + pi[std::size_t(i * 3 + 1)] * w[1] + pi[std::size_t(i * 3 + 2)] * w[2];
    M3 out = p;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) out[std::size_t(row * 3 + col)] *= s[col];
    return out;
}

// Bradford adaptation from white `ws` to white `wd` (von Kries scaling in the Bradford cone space).
M3 bradford(double wsx, double wsy, double wdx, double wdy) {
    const M3 b = {0.8951, 0.2664, -0.1614, -0.7502, 1.7135, 0.0367, 0.0389, -0.0685, 1.0296};
    const auto s = xy_to_xyz(wsx, wsy), d = xy_to_xyz(wdx, wdy);
    double cs[3], cd[3];
    for (int i = 0; i < 3; ++i) {
        cs[i] = b[std::size_t(i * 3)] * s[0] + b[std::size_t(i * 3 + 1)] * s[1] + b[std::size_t(i * 3 + 2)] * s[2];
        cd[i] = b[std::size_t(i * 3)] * d[0] + b[std::size_t(i * 3 + 1)] * d[1] + b[std::size_t(i * 3 + 2)] * d[2];
    }
    const M3 scale = {cd[0] / cs[0], 0, 0, 0, cd[1] / cs[1], 0, 0, 0, cd[2] / cs[2]};
    return mul(inverse(b), mul(scale, b));
}

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

}  // namespace

std::optional<ColorSpace> color_space_by_name(std::string_view name) {
    const std::string n = lower(name);
    if (n == "lin_rec709" || n == "linear" || n == "scene_linear" || n == "lin_srgb" || n == "srgb_linear" ||
        n == "linear rec.709 (srgb)")
        return ColorSpace{"lin_rec709", kRec709, false};
    if (n == "acescg" || n == "aces - acescg")
        return ColorSpace{"acescg", {0.713, 0.293, 0.165, 0.830, 0.128, 0.044, 0.32168, 0.33767}, false};
    if (n == "aces2065-1" || n == "aces")
        return ColorSpace{"aces2065-1", {0.7347, 0.2653, 0.0, 1.0, 0.0001, -0.0770, 0.32168, 0.33767}, false};
    if (n == "lin_rec2020")
        return ColorSpace{"lin_rec2020", {0.708, 0.292, 0.170, 0.797, 0.131, 0.046, 0.3127, 0.3290}, false};
    if (n == "lin_p3d65" || n == "lin_displayp3")
        return ColorSpace{"lin_p3d65", {0.680, 0.320, 0.265, 0.690, 0.150, 0.060, 0.3127, 0.3290}, false};
    if (n == "srgb" || n == "srgb_texture" || n == "srgb - texture") return ColorSpace{"srgb", kRec709, true};
    return std::nullopt;
}

std::array<double, 9> to_rec709_matrix(const Chromaticities& from) {
    M3 m = rgb_to_xyz(from);
    if (std::fabs(from[6] - kRec709[6]) > 1e-5 || std::fabs(from[7] - kRec709[7]) > 1e-5)
        m = mul(bradford(from[6], from[7], kRec709[6], kRec709[7]), m);
    return mul(inverse(rgb_to_xyz(kRec709)), m);
}

Result<bool> convert_to_working_space(Image& image, const ColorSpace& space) {
    const M3 m = to_rec709_matrix(space.primaries);
    bool identity = !space.srgb_encoded;
    for (int i = 0; i < 9; ++i) identity = identity && std::fabs(m[std::size_t(i)] - (i % 4 == 0 ? 1.0 : 0.0)) < 1e-9;
    if (identity || image.rgb.empty()) return false;
    const IoModule& io = io_module();
    if (!io.convert) return Error{diag::ExitCode::Internal, "MissingModule", io.error};
    char error[512] = {0};
    if (io.convert(image.rgb.data(), image.width, image.height, m.data(), space.srgb_encoded ? 1 : 0, error,
                   sizeof error) != 0)
        return Error{diag::ExitCode::Internal, "ColorSpaceConversion", error};
    return true;
}

}  // namespace verve::ibl
