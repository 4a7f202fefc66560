// Quantization and dequantisation of vertex streams (vmesh_geometry.h; docs/formats/vmesh.md,
// "Compact geometry"). Arithmetic is in double and every rounding is explicit, so the bytes do
// not depend on the compiler's float contraction or the thread that runs it.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "verve/formats/vmesh_geometry.h"

namespace verve::vmesh {

std::string_view stream_format_name(StreamFormat f) {
    switch (f) {
        case StreamFormat::Float32: return "float32";
        case StreamFormat::Unorm16: return "unorm16";
        case StreamFormat::Unorm8: return "unorm8";
        case StreamFormat::Oct8: return "oct8";
        case StreamFormat::Oct16: return "oct16";
    }
    return "unknown";
}

std::uint32_t stream_stride(Attribute a, StreamFormat f) {
    const std::uint32_t floats = kAttributeComponents[static_cast<std::size_t>(a)] * 4;
    switch (f) {
        case StreamFormat::Float32: return floats;
        case StreamFormat::Unorm16:
            if (a == Attribute::Position || a == Attribute::Color) return 8;
            return a == Attribute::Uv0 || a == Attribute::Uv1 ? 4 : 0;
        case StreamFormat::Unorm8: return a == Attribute::Color ? 4 : 0;
        case StreamFormat::Oct8: return a == Attribute::Normal || a == Attribute::Tangent ? 4 : 0;
        case StreamFormat::Oct16:
            if (a == Attribute::Normal) return 4;
            return a == Attribute::Tangent ? 8 : 0;
    }
    return 0;
}

bool GeometryEncoding::is_plain() const {
    if (meshopt) return false;
    for (StreamFormat f : formats)
        if (f != StreamFormat::Float32) return false;
    return true;
}

namespace {

constexpr double kDegrees = 57.295779513082320876798;

void put_u16(std::vector<std::uint8_t>& out, std::uint32_t v) {
    out.push_back(static_cast<std::uint8_t>(v & 0xff));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_s(std::vector<std::uint8_t>& out, std::int32_t v, bool wide) {
    const auto u = static_cast<std::uint32_t>(v);
    out.push_back(static_cast<std::uint8_t>(u & 0xff));
    if (wide) out.push_back(static_cast<std::uint8_t>((u >> 8) & 0xff));
}
std::uint32_t get_u16(const std::uint8_t* p) {
    return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8);
}
std::int32_t get_s(const std::uint8_t* p, bool wide) {
    if (!wide) return static_cast<std::int8_t>(p[0]);
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(get_u16(p)));
}

// Levels of an n-bit quantization: 2^n - 1 steps over the range.
double steps_of(std::uint32_t bits) {
    return std::ldexp(1.0, static_cast<int>(bits)) - 1.0;
}

// A range [lo, lo + extent] mapped onto the codes 0..steps inside a 16-bit unorm (steps <= 65535,
// any integer: 2^bits - 1 for a bit count, or the fewest steps an error budget allows): the
// stored float `scale` maps q / 65535 back, so one step is scale / 65535 and the top code
// round(extent / step) stays at or below `steps`. `lo` is a float of the source, so the offset is exact.
struct UnormRange {
    float offset = 0;
    float scale = 0;
    double step = 0;  // scale / 65535, as the decoder computes it
};
UnormRange unorm_range(double lo, double extent, double steps) {
    UnormRange r;
    r.offset = static_cast<float>(lo);
    if (!(extent > 0)) return r;  // every value equal: scale 0, every code 0
    // A hair above extent / steps so that rounding the scale to float never pushes the top value past the
    // last code.
    r.scale = static_cast<float>(extent / steps * 65535.0 * (1.0 + 1e-6));
    r.step = static_cast<double>(r.scale) / 65535.0;
    return r;
}
// The significant bits of codes 0..steps (the VENC record's informative `bits`).
std::uint32_t bits_of(double steps) {
    std::uint32_t b = 1;
    while (b < 16 && steps_of(b) < steps) ++b;
    return b;
}
std::uint32_t unorm_code(double v, const UnormRange& r) {
    if (r.step <= 0) return 0;
    const double q = std::nearbyint((v - r.offset) / r.step);
    return static_cast<std::uint32_t>(std::clamp(q, 0.0, 65535.0));
}
double unorm_value(std::uint32_t q, double offset, double scale) {
    return offset + scale * (q / 65535.0);
}

// The fewest steps in [1, 65535] whose worst-case error (half a step along each of `axes` axes)
// stays within `budget`; 0 when even 65535 do not. Any step count is
// valid (the scale is a float), so the budget is met without rounding up to a power of two, which
// would spend up to a bit per axis more than the budget needs.
double auto_steps(double extent, double budget, double axes) {
    if (extent <= 0) return 1;
    if (!(budget > 0)) return 0;
    const double steps = std::ceil(std::sqrt(axes) * 0.5 * extent / budget * (1.0 + 4e-6));
    if (steps > 65535) return 0;
    return std::max(steps, 1.0);
}

GeometryErrors::value_type quantize_positions(Submesh& s, const QuantizeOptions& o, const QuantizeContext& c) {
    constexpr auto kP = static_cast<std::size_t>(Attribute::Position);
    const std::vector<float>& p = s.attributes[kP];
    std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = 0; i < p.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], static_cast<double>(p[i]));
        hi[i % 3] = std::max(hi[i % 3], static_cast<double>(p[i]));
    }
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    // Whether some vertex's Euclidean error with `n` steps exceeds `budget`: the pass stops at the
    // first such vertex (sqrt is monotonic, so this is exactly "the largest error exceeds it").
    auto exceeds = [&](double n, double budget) {
        std::array<UnormRange, 3> r{};
        for (std::size_t k = 0; k < 3; ++k) r[k] = unorm_range(lo[k], extent, n);
        double worst = 0;
        for (std::size_t v = 0; v < s.vertex_count; ++v) {
            double d2 = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const double x = p[v * 3 + k];
                const double back = unorm_value(unorm_code(x, r[k]), r[k].offset, r[0].scale);
                d2 += (back - x) * (back - x);
            }
            if (d2 > worst) {
                worst = d2;
                if (std::sqrt(worst) > budget) return true;
            }
        }
        return false;
    };
    double steps = steps_of(o.position_bits);
    if (o.position_bits == 0) {
        const double budget = o.position_budget * c.scene_diagonal;
        steps = auto_steps(extent, budget, 3.0);
        if (steps == 0) steps = 65535;  // the budget is below 16 bits of this submesh: the finest we have
        // The bound above is the worst case (every axis off by half a step at once); the vertices
        // a submesh has may all stay within the budget with fewer steps, which meshopt then codes
        // in fewer bytes. The measured error decides, so the budget still holds exactly; each
        // probe is one pass over the vertices, and large submeshes, whose measured error is near
        // the bound, stop at the first of each kind.
        // Halving first (vertices on a coarse grid, e.g. a box's corners, pass all the way down),
        // then 5% at a time: at most 32 probes.
        for (const double factor : {0.5, 0.95}) {
            for (int probe = 0; probe < 16 && steps > 1; ++probe) {
                const double fewer = std::max(1.0, std::floor(steps * factor));
                if (exceeds(fewer, budget)) break;
                steps = fewer;
            }
        }
    }
    const std::uint32_t bits = bits_of(steps);
    // One scale for the three axes (the largest extent), so that dequantising is a uniform scale.
    std::array<UnormRange, 3> axes{};
    for (std::size_t k = 0; k < 3; ++k) axes[k] = unorm_range(lo[k], extent, steps);
    GeometryEncoding& g = s.geometry;
    g.formats[kP] = StreamFormat::Unorm16;
    g.bits[kP] = static_cast<std::uint8_t>(bits);
    g.position_scale = axes[0].scale;
    for (std::size_t k = 0; k < 3; ++k) g.position_offset[k] = axes[k].offset;
    const float scale = g.position_scale;
    std::vector<std::uint8_t>& out = g.packed[kP].edit();
    out.clear();
    out.reserve(std::size_t{s.vertex_count} * 8);
    StreamError e{StreamFormat::Unorm16, bits, 0, true};
    for (std::size_t v = 0; v < s.vertex_count; ++v) {
        double d2 = 0;
        for (std::size_t k = 0; k < 3; ++k) {
            const double x = p[v * 3 + k];
            const std::uint32_t q = unorm_code(x, axes[k]);
            put_u16(out, q);
            const double back = unorm_value(q, axes[k].offset, scale);
            d2 += (back - x) * (back - x);
        }
        put_u16(out, 0);
        e.max_error = std::max(e.max_error, std::sqrt(d2));
    }
    return e;
}

GeometryErrors::value_type quantize_uvs(Submesh& s, Attribute a, const QuantizeOptions& o, std::uint32_t texels) {
    const auto ai = static_cast<std::size_t>(a);
    const std::size_t set = a == Attribute::Uv0 ? 0 : 1;
    const std::vector<float>& uv = s.attributes[ai];
    std::array<double, 2> lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
    for (std::size_t i = 0; i < uv.size(); ++i) {
        lo[i % 2] = std::min(lo[i % 2], static_cast<double>(uv[i]));
        hi[i % 2] = std::max(hi[i % 2], static_cast<double>(uv[i]));
    }
    double su = steps_of(o.uv_bits), sv = su;
    if (o.uv_bits == 0) {
        // Half a step per axis is the worst error along that axis; the budget is per axis in texels.
        // Each axis gets its own step count (the transform has a scale per axis).
        const double budget = texels > 0 ? o.uv_budget_texels / texels : 0.25 / 4096.0;
        su = auto_steps(hi[0] - lo[0], budget, 1.0);
        sv = auto_steps(hi[1] - lo[1], budget, 1.0);
        if (su == 0 || sv == 0) return {StreamFormat::Float32, 32, 0, true};  // the range needs float
    }
    const std::uint32_t bits = bits_of(std::max(su, sv));
    std::array<UnormRange, 2> axes{unorm_range(lo[0], hi[0] - lo[0], su), unorm_range(lo[1], hi[1] - lo[1], sv)};
    GeometryEncoding& g = s.geometry;
    g.formats[ai] = StreamFormat::Unorm16;
    g.bits[ai] = static_cast<std::uint8_t>(bits);
    g.uv_transform[set] = {axes[0].offset, axes[1].offset, axes[0].scale, axes[1].scale};
    std::vector<std::uint8_t>& out = g.packed[ai].edit();
    out.clear();
    out.reserve(std::size_t{s.vertex_count} * 4);
    StreamError e{StreamFormat::Unorm16, bits, 0, true};
    for (std::size_t v = 0; v < s.vertex_count; ++v)
        for (std::size_t k = 0; k < 2; ++k) {
            const double x = uv[v * 2 + k];
            const std::uint32_t q = unorm_code(x, axes[k]);
            put_u16(out, q);
            e.max_error = std::max(e.max_error, std::abs(unorm_value(q, axes[k].offset, axes[k].scale) - x));
        }
    return e;
}

// cos of 100 / max_q degrees (0.79 at 8 bits, 0.003 at 16): oct_encode refines the codes of the
// vectors its nearest grid point is farther from than this.
double oct_refine_cos(std::int32_t max_q) {
    return std::cos(100.0 / max_q / kDegrees);
}

// oct_encode with the threshold `cos_refine` (cos of 100 / max_q degrees) computed by the caller,
// once per stream rather than per vector, and the chosen code's oct_decode in `back`.
std::array<std::int32_t, 2> oct_encode_back(std::span<const float, 3> n, std::int32_t max_q, double cos_refine,
                                            std::array<float, 3>& back) {
    const double x = n[0], y = n[1], z = n[2];
    const double l1 = std::abs(x) + std::abs(y) + std::abs(z);
    if (!(l1 > 0)) {
        back = oct_decode(0, 0, max_q);
        return {0, 0};
    }
    double px = x / l1, py = y / l1;
    if (z < 0) {
        const double fx = (1 - std::abs(py)) * (px >= 0 ? 1 : -1);
        const double fy = (1 - std::abs(px)) * (py >= 0 ? 1 : -1);
        px = fx;
        py = fy;
    }
    // The nearest grid point first. Where its direction is off by more than kRefine (a fraction of
    // one grid step's angle), the survey's precise variant: of the four grid points around
    // (px, py), the closest direction. Refining only those keeps the codes of neighbouring vertices
    // as smooth as plain rounding (what meshopt's delta coding compresses) while bounding the error
    // by the precise variant's (8 bits: 0.8 degrees instead of rounding's 1.2).
    const std::array<std::int32_t, 2> nearest{static_cast<std::int32_t>(std::nearbyint(px * max_q)),
                                              static_cast<std::int32_t>(std::nearbyint(py * max_q))};
    // cos_refine is compared with the dot product (dn is unit length) so that most vectors cost no
    // trigonometry.
    const auto dn = oct_decode(nearest[0], nearest[1], max_q);
    back = dn;
    if (dn[0] * x + dn[1] * y + dn[2] * z >= cos_refine * std::sqrt(x * x + y * y + z * z)) return nearest;
    const double gx = std::floor(px * max_q), gy = std::floor(py * max_q);
    std::array<std::int32_t, 2> best = nearest;
    double best_dot = dn[0] * x + dn[1] * y + dn[2] * z;
    for (int dx = 0; dx <= 1; ++dx)
        for (int dy = 0; dy <= 1; ++dy) {
            const auto qx = static_cast<std::int32_t>(std::clamp(gx + dx, double(-max_q), double(max_q)));
            const auto qy = static_cast<std::int32_t>(std::clamp(gy + dy, double(-max_q), double(max_q)));
            const auto d = oct_decode(qx, qy, max_q);
            const double dot = (d[0] * x + d[1] * y + d[2] * z);
            if (dot > best_dot) {
                best_dot = dot;
                best = {qx, qy};
                back = d;
            }
        }
    return best;
}

GeometryErrors::value_type quantize_directions(Submesh& s, Attribute a, std::uint32_t bits) {
    const auto ai = static_cast<std::size_t>(a);
    const bool tangent = a == Attribute::Tangent;
    const bool wide = bits > 8;
    const std::int32_t max_q = wide ? 32767 : 127;
    const std::size_t n = kAttributeComponents[ai];
    const std::vector<float>& src = s.attributes[ai];
    GeometryEncoding& g = s.geometry;
    g.formats[ai] = wide ? StreamFormat::Oct16 : StreamFormat::Oct8;
    g.bits[ai] = static_cast<std::uint8_t>(wide ? 16 : 8);
    std::vector<std::uint8_t>& out = g.packed[ai].edit();
    out.clear();
    out.reserve(std::size_t{s.vertex_count} * stream_stride(a, g.formats[ai]));
    StreamError e{g.formats[ai], g.bits[ai], 0, true};
    // The worst vertex by its cosine (monotonic in the angle); its angle is computed once, exactly.
    double worst_cos = INFINITY;
    std::size_t worst = 0;
    std::array<float, 3> worst_back{};
    const double cos_refine = oct_refine_cos(max_q);
    for (std::size_t v = 0; v < s.vertex_count; ++v) {
        const std::span<const float, 3> d(&src[v * n], 3);
        std::array<float, 3> back;
        const auto q = oct_encode_back(d, max_q, cos_refine, back);
        put_s(out, q[0], wide);
        put_s(out, q[1], wide);
        if (tangent) {
            put_s(out, src[v * n + 3] < 0 ? -max_q : max_q, wide);
            put_s(out, 0, wide);
        } else if (!wide) {
            put_s(out, 0, false);
            put_s(out, 0, false);
        }
        const double len = std::sqrt(double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2]);
        const double c = len > 0 ? (back[0] * double(d[0]) + back[1] * double(d[1]) + back[2] * double(d[2])) / len : 1;
        if (c < worst_cos) {
            worst_cos = c;
            worst = v;
            worst_back = back;
        }
    }
    if (s.vertex_count > 0) e.max_error = angle_degrees(worst_back, std::span<const float, 3>(&src[worst * n], 3));
    return e;
}

GeometryErrors::value_type quantize_colors(Submesh& s, std::uint32_t bits) {
    constexpr auto kC = static_cast<std::size_t>(Attribute::Color);
    const std::vector<float>& c = s.attributes[kC];
    for (float v : c)
        if (!(v >= 0.0f && v <= 1.0f)) return {StreamFormat::Float32, 32, 0, true};  // unorm cannot hold it
    const bool wide = bits > 8;
    const double max_q = wide ? 65535.0 : 255.0;
    GeometryEncoding& g = s.geometry;
    g.formats[kC] = wide ? StreamFormat::Unorm16 : StreamFormat::Unorm8;
    g.bits[kC] = static_cast<std::uint8_t>(wide ? 16 : 8);
    std::vector<std::uint8_t>& out = g.packed[kC].edit();
    out.clear();
    StreamError e{g.formats[kC], g.bits[kC], 0, true};
    for (float v : c) {
        const auto q = static_cast<std::uint32_t>(std::nearbyint(v * max_q));
        if (wide) {
            put_u16(out, q);
        } else {
            out.push_back(static_cast<std::uint8_t>(q));
        }
        e.max_error = std::max(e.max_error, std::abs(q / max_q - v));
    }
    return e;
}

}  // namespace

std::array<std::int32_t, 2> oct_encode(std::span<const float, 3> n, std::int32_t max_q) {
    std::array<float, 3> back{};
    return oct_encode_back(n, max_q, oct_refine_cos(max_q), back);
}

std::array<float, 3> oct_decode(std::int32_t qx, std::int32_t qy, std::int32_t max_q) {
    // GL's snorm conversion, then the fold of the lower hemisphere (the shader does the same).
    const double ex = std::max(double(qx) / max_q, -1.0), ey = std::max(double(qy) / max_q, -1.0);
    double x = ex, y = ey;
    const double z = 1 - std::abs(ex) - std::abs(ey);
    const double t = std::max(-z, 0.0);
    x += x >= 0 ? -t : t;
    y += y >= 0 ? -t : t;
    const double len = std::sqrt(x * x + y * y + z * z);
    return {static_cast<float>(x / len), static_cast<float>(y / len), static_cast<float>(z / len)};
}

double angle_degrees(std::span<const float, 3> a, std::span<const float, 3> b) {
    const double cx = double(a[1]) * b[2] - double(a[2]) * b[1];
    const double cy = double(a[2]) * b[0] - double(a[0]) * b[2];
    const double cz = double(a[0]) * b[1] - double(a[1]) * b[0];
    const double dot = double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2];
    const double cross = std::sqrt(cx * cx + cy * cy + cz * cz);
    if (cross == 0 && dot == 0) return 0;
    return std::atan2(cross, dot) * kDegrees;  // atan2 keeps small angles exact, unlike acos(dot)
}

StreamError quantize_stream(Submesh& s, Attribute a, const QuantizeOptions& o, const QuantizeContext& c) {
    if (s.attributes[static_cast<std::size_t>(a)].empty()) return {};
    switch (a) {
        case Attribute::Position: return quantize_positions(s, o, c);
        case Attribute::Normal: return quantize_directions(s, a, o.normal_bits);
        case Attribute::Tangent: return quantize_directions(s, a, o.tangent_bits);
        case Attribute::Uv0: return quantize_uvs(s, a, o, c.uv_texels[0]);
        case Attribute::Uv1: return quantize_uvs(s, a, o, c.uv_texels[1]);
        case Attribute::Color: return quantize_colors(s, o.color_bits);
        case Attribute::Count: break;
    }
    return {};
}

GeometryErrors quantize_geometry(Submesh& s, const QuantizeOptions& o, const QuantizeContext& c) {
    GeometryErrors errors{};
    for (std::size_t a = 0; a < kAttributeCount; ++a) errors[a] = quantize_stream(s, static_cast<Attribute>(a), o, c);
    return errors;
}

void dequantize_geometry(Submesh& s) {
    for (std::size_t a = 0; a < kAttributeCount; ++a) dequantize_stream(s, static_cast<Attribute>(a));
}

void dequantize_stream(Submesh& s, Attribute attribute) {
    const GeometryEncoding& g = s.geometry;
    const std::size_t count = s.vertex_count;
    const auto a = static_cast<std::size_t>(attribute);
    {
        const StreamFormat f = g.formats[a];
        if (f == StreamFormat::Float32) return;
        const std::uint32_t stride = stream_stride(attribute, f);
        const std::uint8_t* in = std::as_const(g.packed[a]).data();
        std::vector<float>& out = s.attributes[a].edit();
        out.assign(count * kAttributeComponents[a], 0.0f);
        for (std::size_t v = 0; v < count; ++v) {
            const std::uint8_t* p = in + v * stride;
            float* o = &out[v * kAttributeComponents[a]];
            switch (attribute) {
                case Attribute::Position:
                    for (std::size_t k = 0; k < 3; ++k)
                        o[k] =
                            static_cast<float>(unorm_value(get_u16(p + 2 * k), g.position_offset[k], g.position_scale));
                    break;
                case Attribute::Uv0:
                case Attribute::Uv1: {
                    const auto& t = g.uv_transform[attribute == Attribute::Uv0 ? 0 : 1];
                    for (std::size_t k = 0; k < 2; ++k)
                        o[k] = static_cast<float>(unorm_value(get_u16(p + 2 * k), t[k], t[k + 2]));
                    break;
                }
                case Attribute::Normal:
                case Attribute::Tangent: {
                    const bool wide = f == StreamFormat::Oct16;
                    const std::int32_t max_q = wide ? 32767 : 127;
                    const std::size_t w = wide ? 2 : 1;
                    const auto d = oct_decode(get_s(p, wide), get_s(p + w, wide), max_q);
                    std::memcpy(o, d.data(), 12);
                    if (attribute == Attribute::Tangent) o[3] = get_s(p + 2 * w, wide) < 0 ? -1.0f : 1.0f;
                    break;
                }
                case Attribute::Color:
                    for (std::size_t k = 0; k < 4; ++k)
                        o[k] = f == StreamFormat::Unorm16 ? static_cast<float>(get_u16(p + 2 * k) / 65535.0)
                                                          : static_cast<float>(p[k] / 255.0);
                    break;
                case Attribute::Count: break;
            }
        }
    }
}

}  // namespace verve::vmesh
