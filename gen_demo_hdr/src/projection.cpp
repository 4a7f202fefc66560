// Equirect and cube-layout conversions (conventions in projection.h).
#include "verve/gen_demo_hdr/projection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace verve::ibl {

std::string_view layout_name(Layout l) {
    switch (l) {
        case Layout::Equirect: return "equirect";
        case Layout::StripHorizontal: return "strip_horizontal";
        case Layout::StripVertical: return "strip_vertical";
        case Layout::CrossHorizontal: return "cross_horizontal";
        case Layout::CrossVertical: return "cross_vertical";
    }
    return "unknown";
}

std::optional<Layout> detect_layout(std::uint32_t w, std::uint32_t h) {
    if (w == 0 || h == 0) return std::nullopt;
    if (w == 1 && h == 1) return Layout::Equirect;
    if (w == 2 * h) return Layout::Equirect;
    if (w == 6 * h) return Layout::StripHorizontal;
    if (h == 6 * w) return Layout::StripVertical;
    if (w % 4 == 0 && 3 * w == 4 * h) return Layout::CrossHorizontal;
    if (w % 3 == 0 && 4 * w == 3 * h) return Layout::CrossVertical;
    return Layout::Equirect;
}

Vec3 equirect_direction(float u, float v) {
    const double phi = (double(u) - 0.5) * 2.0 * std::numbers::pi;
    const double theta = double(v) * std::numbers::pi;
    const double st = std::sin(theta);
    return {float(st * std::sin(phi)), float(std::cos(theta)), float(-st * std::cos(phi))};
}

void direction_to_equirect(const Vec3& d, float& u, float& v) {
    const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // Float atan2 / acos: their ~1e-7 rad error is far below any input texel.
    constexpr float kInv2Pi = float(0.5 / std::numbers::pi);
    constexpr float kInvPi = float(1.0 / std::numbers::pi);
    u = 0.5f + std::atan2(d[0], -d[2]) * kInv2Pi;
    v = std::acos(std::clamp(d[1] / len, -1.0f, 1.0f)) * kInvPi;
}

std::array<double, 3> equirect_integral(const Image& image) {
    std::array<double, 3> sum{0, 0, 0};
    const double dphi = 2.0 * std::numbers::pi / image.width;
    for (std::uint32_t y = 0; y < image.height; ++y) {
        // Row y spans theta in [y, y + 1] * pi / h: solid angle dphi (cos theta0 - cos theta1).
        const double t0 = double(y) * std::numbers::pi / image.height;
        const double t1 = double(y + 1) * std::numbers::pi / image.height;
        const double omega = dphi * (std::cos(t0) - std::cos(t1));
        std::array<double, 3> row{0, 0, 0};
        for (std::uint32_t x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c)
                row[std::size_t(c)] += image.rgb[(std::size_t(y) * image.width + x) * 3 + std::size_t(c)];
        for (int c = 0; c < 3; ++c) sum[std::size_t(c)] += row[std::size_t(c)] * omega;
    }
    return sum;
}

Image halve_equirect(const Image& image) {
    const std::uint32_t w = image.width / 2, h = image.height / 2;
    Image out(w, h, kUninitialised);  // every texel written below
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, h, 16), [&](const auto& rows) {
        for (std::uint32_t y = rows.begin(); y != rows.end(); ++y) {
            // Input rows 2y and 2y + 1: solid angles proportional to cos(theta0) - cos(theta1).
            const double ta = double(2 * y) * std::numbers::pi / image.height;
            const double tb = double(2 * y + 1) * std::numbers::pi / image.height;
            const double tc = double(2 * y + 2) * std::numbers::pi / image.height;
            const double oa = std::cos(ta) - std::cos(tb), ob = std::cos(tb) - std::cos(tc);
            const float wa = float(0.5 * oa / (oa + ob)), wb = float(0.5 * ob / (oa + ob));
            const float* ra = &image.rgb[std::size_t(2 * y) * image.width * 3];
            const float* rb = ra + std::size_t(image.width) * 3;
            float* q = &out.rgb[std::size_t(y) * w * 3];
            for (std::size_t x = 0; x < std::size_t(w) * 3; x += 3)
                for (std::size_t c = 0; c < 3; ++c)
                    q[x + c] = (ra[2 * x + c] + ra[2 * x + 3 + c]) * wa + (rb[2 * x + c] + rb[2 * x + 3 + c]) * wb;
        }
    });
    return out;
}

namespace {

bool should_halve_equirect(const Image& image, std::uint32_t size) {
    return image.width >= 16 * std::uint64_t(size) && image.width % 2 == 0 && image.height % 2 == 0;
}

}  // namespace

std::optional<Image> reduce_equirect_for(const Image& image, std::uint32_t size) {
    if (!should_halve_equirect(image, size)) return std::nullopt;
    Image out = halve_equirect(image);
    while (should_halve_equirect(out, size)) out = halve_equirect(out);
    return out;
}

namespace {

// A bilinear lookup of the equirect split into its two axes, so that the resampling computes the
// column part of the side faces once per column and the row part of a sub-row once for all four
// side faces: offsets (in floats) of the two texels along the axis and the weight of the second.
struct Tap {
    std::uint32_t at0, at1;
    float frac;
};

Tap column_tap(const Image& im, float u) {
    const float px = u * float(im.width) - 0.5f;
    const float fx0 = std::floor(px);
    // u in [0, 1] puts fx0 in [-1, w - 1] (larger only through rounding): wrap with compares
    // instead of integer divisions (the hot path of the resampling).
    const auto w = std::int64_t(im.width);
    std::int64_t x0 = std::int64_t(fx0);
    if (x0 < 0 || x0 >= w) x0 = ((x0 % w) + w) % w;
    const std::int64_t x1 = x0 + 1 == w ? 0 : x0 + 1;
    return {std::uint32_t(x0), std::uint32_t(x1), px - fx0};
}

Tap row_tap(const Image& im, float v) {
    const float py = std::clamp(v * float(im.height) - 0.5f, 0.0f, float(im.height - 1));
    const float fy0 = std::floor(py);
    const auto y0 = std::uint32_t(fy0);
    const std::uint32_t y1 = std::min(y0 + 1, im.height - 1);
    return {y0, y1, py - fy0};
}

// One texel's three channels in the first lanes of a 4-float vector (the fourth 0): the bilinear
// lookup and its double accumulation then run as a few vector operations instead of three scalar
// chains, each lane the same IEEE operations in the same order as the scalar code (so the same bits).
using Float4 = float __attribute__((vector_size(16)));
using Double2 = double __attribute__((vector_size(16)));

// The image as one Float4 per texel: a texel is then one aligned load instead of three scalar
// loads and two shuffles (the resampling reads each texel ~12 times; the copy costs one pass).
std::vector<Float4> padded_texels(const Image& im) {
    std::vector<Float4> out(std::size_t(im.width) * im.height);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 1 << 14), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            out[i] = Float4{im.rgb[3 * i], im.rgb[3 * i + 1], im.rgb[3 * i + 2], 0.0f};
    });
    return out;
}

// `src`: the padded texels, `stride`: texels per row (the width).
[[gnu::always_inline]] inline Float4 equirect_bilinear(const Float4* src, std::size_t stride, const Tap& col,
                                                       const Tap& row) {
    const Float4* r0 = src + std::size_t(row.at0) * stride;
    const Float4* r1 = src + std::size_t(row.at1) * stride;
    const Float4 a0 = r0[col.at0], a1 = r0[col.at1];
    const Float4 b0 = r1[col.at0], b1 = r1[col.at1];
    const Float4 top = a0 + (a1 - a0) * col.frac;
    const Float4 bot = b0 + (b1 - b0) * col.frac;
    return top + (bot - top) * row.frac;
}

}  // namespace

CubeMap equirect_to_cube(const Image& image, std::uint32_t size, float density) {
    CubeMap cube(size, kUninitialised);  // every texel written below (each row y of each face)
    // Input texels per output texel along a face at its centre: (w / 2 pi) / (n / 2).
    const double ratio = double(image.width) / (std::numbers::pi * size);
    const int k = std::clamp(int(std::ceil(double(density) * ratio)), 1, 8);
    // Sub-sample j of a face row sits at face coordinate g[j] (the same along a and b); sub-sample
    // (ja, jb) of every face has the same solid-angle weight dA / (1 + a^2 + b^2)^(3/2).
    const std::size_t m = std::size_t(size) * std::size_t(k);
    // Sub-sample j and m - 1 - j mirror each other about the face centre: g is made exactly odd
    // (the upper half computed, the lower half negated), so that every table below is computed on
    // one quadrant of (|a|, |b|) only and signs are applied exactly.
    std::vector<float> g(m);
    const std::size_t half = (m + 1) / 2, lower = m - half;  // g[lower + q] >= 0 for q < half
    for (std::size_t j = lower; j < m; ++j)
        g[j] = 2.0f * (float(j / std::size_t(k)) + (float(j % std::size_t(k)) + 0.5f) / float(k)) / float(size) - 1.0f;
    if (m % 2 == 1) g[lower] = 0.0f;
    for (std::size_t j = 0; j < lower; ++j) g[j] = -g[m - 1 - j];
    const auto quadrant = [&](std::size_t j) { return j >= lower ? j - lower : m - 1 - j - lower; };
    // The equirect coordinates of every sub-sample, from the face symmetries instead of 6 atan2 and
    // acos per sub-sample: the four side faces (+X, -X, +Z, -Z: y = -b / L, L = |(1, a, b)|) share
    // v, and their u depends on a alone (a quarter turn apart); +Y and -Y share v = acos(+-1 / L)
    // (v_bottom = 1 - v_top) and need their own u. The atan2 arguments are the unnormalised
    // direction components (atan2 is scale-invariant).
    constexpr float kInv2Pi = float(0.5 / std::numbers::pi);
    constexpr float kInvPi = float(1.0 / std::numbers::pi);
    // Side faces' u per column: +X (1, -b, -a), -X (-1, -b, a), +Z (a, -b, 1), -Z (-a, -b, -1).
    std::array<std::vector<Tap>, kFaces> u_side;
    for (const int f : {0, 1, 4, 5}) {
        u_side[std::size_t(f)].resize(m);
        for (std::size_t ja = 0; ja < m; ++ja) {
            const float a = g[ja];
            const float x = f == 0 ? 1.0f : f == 1 ? -1.0f : f == 4 ? a : -a;
            const float z = f == 0 ? -a : f == 1 ? a : f == 4 ? 1.0f : -1.0f;
            u_side[std::size_t(f)][ja] = column_tap(image, 0.5f + std::atan2(x, -z) * kInv2Pi);
        }
    }
    // Per quadrant cell (|a|, |b|) = (g[lower + qa], g[lower + qb]): the sub-sample's solid-angle
    // weight, v of the +Y face (acos(1 / L)), v of the side faces for b >= 0 (acos(-|b| / L);
    // b < 0 gives 1 - that), and atan2(|a|, |b|), from which both polar faces' u follow by sign
    // (a quarter of the acos and atan2 calls of a table per sub-sample, and each computed once).
    const std::size_t cells = half * half;
    std::vector<double> q_weight(cells);
    std::vector<float> q_v_top(cells), q_v_side(cells), q_angle(cells);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, half, 16), [&](const auto& rows) {
        for (std::size_t qb = rows.begin(); qb != rows.end(); ++qb)
            for (std::size_t qa = 0; qa < half; ++qa) {
                const float a = g[lower + qa], b = g[lower + qb];
                const std::size_t t = qb * half + qa;
                const double r2 = 1.0 + double(a) * a + double(b) * b;
                q_weight[t] = 1.0 / (r2 * std::sqrt(r2));
                const float inv_len = 1.0f / std::sqrt(1.0f + a * a + b * b);
                q_v_side[t] = std::acos(std::clamp(-b * inv_len, -1.0f, 1.0f)) * kInvPi;
                q_v_top[t] = std::acos(std::clamp(inv_len, -1.0f, 1.0f)) * kInvPi;
                q_angle[t] = std::atan2(a, b);
            }
    });
    constexpr float kPi = std::numbers::pi_v<float>;
    const std::vector<Float4> texels = padded_texels(image);
    // One task per pair of texel rows y and size - 1 - y (mirrored in b), for all six faces (the
    // sub-rows' tables live in the task). Sub-row j of y and sub-row k - 1 - j of size - 1 - y share
    // their quadrant cells: the same weights and polar row taps, and the polar column taps swap
    // between +Y and -Y (atan2(a, b) and atan2(a, -b)), so four sub-samples cost one cell's taps.
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, (size + 1) / 2), [&](const auto& pairs) {
        const std::size_t row_cells = std::size_t(k) * m;
        // Per sub-sample of the two rows (row r's sub-row j at (r k + j) m): the row tap of the
        // side faces (shared by all four), and the column and row taps of +Y and -Y.
        std::vector<double> weight(2 * row_cells);
        std::vector<Tap> v_side(2 * row_cells), v_top(2 * row_cells), v_bottom(2 * row_cells), u_top(2 * row_cells),
            u_bottom(2 * row_cells);
        std::vector<double> wsum(size);
        for (std::uint32_t p = pairs.begin(); p != pairs.end(); ++p) {
            const std::uint32_t ys[2] = {p, size - 1 - p};
            const int rows = ys[0] == ys[1] ? 1 : 2;
            for (std::size_t j = 0; j < std::size_t(k); ++j) {
                const std::size_t jb = std::size_t(ys[0]) * std::size_t(k) + j;
                // Row 1's sub-row k - 1 - j is jb's mirror m - 1 - jb (never the centre: it has
                // the other sign of b).
                const bool b_neg[2] = {jb < lower, !(jb < lower)};
                const std::size_t base[2] = {j * m, (std::size_t(k) + std::size_t(k) - 1 - j) * m};
                const std::size_t qb = quadrant(jb);
                // Sub-samples ja and m - 1 - ja share their quadrant cell too: the same weight and
                // row taps (v depends on |a|); the column taps differ by the sign of a.
                for (std::size_t qa = 0; qa < half; ++qa) {
                    const std::size_t q = qb * half + qa;
                    const std::size_t ja_pos = lower + qa, ja_neg = m - 1 - ja_pos;
                    const Tap top_row = row_tap(image, q_v_top[q]);
                    const Tap bottom_row = row_tap(image, 1.0f - q_v_top[q]);
                    // atan2(a, b) and atan2(a, -b) from atan2(|a|, |b|) in [0, pi/2]: +Y (a, 1, b)
                    // takes the near angle where b < 0, -Y (a, -1, -b) where b >= 0.
                    const float near_b = q_angle[q], far_b = kPi - q_angle[q];
                    const Tap near_pos = column_tap(image, 0.5f + near_b * kInv2Pi);
                    const Tap far_pos = column_tap(image, 0.5f + far_b * kInv2Pi);
                    const Tap near_neg = column_tap(image, 0.5f + -near_b * kInv2Pi);
                    const Tap far_neg = column_tap(image, 0.5f + -far_b * kInv2Pi);
                    for (int r = 0; r < rows; ++r) {
                        const std::size_t t_pos = base[r] + ja_pos, t_neg = base[r] + ja_neg;
                        const bool bn = b_neg[r];
                        const Tap side_row = row_tap(image, bn ? 1.0f - q_v_side[q] : q_v_side[q]);
                        weight[t_pos] = weight[t_neg] = q_weight[q];
                        v_top[t_pos] = v_top[t_neg] = top_row;
                        v_bottom[t_pos] = v_bottom[t_neg] = bottom_row;
                        v_side[t_pos] = v_side[t_neg] = side_row;
                        u_bottom[t_pos] = bn ? far_pos : near_pos;
                        u_top[t_pos] = bn ? near_pos : far_pos;
                        if (ja_neg != ja_pos) {
                            u_bottom[t_neg] = bn ? far_neg : near_neg;
                            u_top[t_neg] = bn ? near_neg : far_neg;
                        }
                    }
                }
            }
            // Hoisted out of the loops: the compiler cannot prove that the stores into the cube do
            // not alias the image or the tables.
            const Float4* src = texels.data();
            const std::size_t stride = image.width;
            float* dst = cube.rgb.data();
            for (int r = 0; r < rows; ++r) {
                const std::uint32_t y = ys[r];
                const std::size_t off = std::size_t(r) * row_cells;
                const double* wt = weight.data() + off;
                // The weight sum of texel x is the same on every face (the weights depend on the
                // sub-sample's place on the face only): summed once for the six.
                for (std::uint32_t x = 0; x < size; ++x) {
                    double s = 0;
                    for (int j = 0; j < k; ++j)
                        for (int i = 0; i < k; ++i)
                            s += wt[std::size_t(j) * m + std::size_t(x) * std::size_t(k) + std::size_t(i)];
                    wsum[x] = s;
                }
                for (int f = 0; f < kFaces; ++f) {
                    const bool side = f != 2 && f != 3;
                    // Side faces: the column tap per sub-sample column, the shared row taps; +Y and
                    // -Y their own of both.
                    const Tap* cols =
                        side ? u_side[std::size_t(f)].data() : (f == 2 ? u_top.data() : u_bottom.data()) + off;
                    const std::size_t col_row = side ? 0 : m;  // the column table's stride per sub-row
                    const Tap* taps = (side ? v_side.data() : f == 2 ? v_top.data() : v_bottom.data()) + off;
                    for (std::uint32_t x = 0; x < size; ++x) {
                        Double2 acc_rg{0, 0}, acc_b{0, 0};
                        for (int j = 0; j < k; ++j) {
                            const std::size_t t0 = std::size_t(j) * m + std::size_t(x) * std::size_t(k);
                            const Tap* col = cols + std::size_t(j) * col_row + std::size_t(x) * std::size_t(k);
                            for (int i = 0; i < k; ++i) {
                                const Float4 rgb = equirect_bilinear(src, stride, col[i], taps[t0 + std::size_t(i)]);
                                const double w = wt[t0 + std::size_t(i)];
                                acc_rg += w * Double2{double(rgb[0]), double(rgb[1])};
                                acc_b += w * Double2{double(rgb[2]), 0.0};
                            }
                        }
                        float* q = dst + cube.texel_index(f, x, y);
                        q[0] = float(acc_rg[0] / wsum[x]);
                        q[1] = float(acc_rg[1] / wsum[x]);
                        q[2] = float(acc_b[0] / wsum[x]);
                    }
                }
            }
        }
    });
    return cube;
}

namespace {

struct Cell {
    std::uint32_t col, row;
    int kind;  // which net formula (see projection.h): 0..5 GL face as is, 6 = -Z turned 180 degrees
};

Vec3 cell_direction(int kind, float a, float b) {
    if (kind == 6) return face_direction(5, -a, -b);
    return face_direction(kind, a, b);
}

}  // namespace

CubeMap layout_to_cube(const Image& image, Layout layout) {
    std::uint32_t n = 0;
    std::vector<Cell> cells;
    switch (layout) {
        case Layout::StripHorizontal:
            n = image.height;
            for (int f = 0; f < 6; ++f) cells.push_back({std::uint32_t(f), 0, f});
            break;
        case Layout::StripVertical:
            n = image.width;
            for (int f = 0; f < 6; ++f) cells.push_back({0, std::uint32_t(f), f});
            break;
        case Layout::CrossHorizontal:
            n = image.width / 4;
            cells = {{1, 0, 2}, {0, 1, 1}, {1, 1, 4}, {2, 1, 0}, {3, 1, 5}, {1, 2, 3}};
            break;
        case Layout::CrossVertical:
            n = image.width / 3;
            cells = {{1, 0, 2}, {0, 1, 1}, {1, 1, 4}, {2, 1, 0}, {1, 2, 3}, {1, 3, 6}};
            break;
        case Layout::Equirect: return {};
    }
    CubeMap cube(n);
    for (const Cell& cell : cells)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const float a = 2.0f * (float(x) + 0.5f) / float(n) - 1.0f;
                const float b = 2.0f * (float(y) + 0.5f) / float(n) - 1.0f;
                // A texel centre maps onto a texel centre of the GL face: an exact permutation.
                const FaceCoord fc = direction_to_face(cell_direction(cell.kind, a, b));
                const auto tx = std::uint32_t(std::clamp(int((fc.a + 1.0f) * 0.5f * float(n)), 0, int(n) - 1));
                const auto ty = std::uint32_t(std::clamp(int((fc.b + 1.0f) * 0.5f * float(n)), 0, int(n) - 1));
                const std::size_t src = (std::size_t(cell.row * n + y) * image.width + cell.col * n + x) * 3;
                float* dst = &cube.rgb[cube.texel_index(fc.face, tx, ty)];
                for (int c = 0; c < 3; ++c) dst[c] = image.rgb[src + std::size_t(c)];
            }
    return cube;
}

}  // namespace verve::ibl
