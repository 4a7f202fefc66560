// The coded morph atlas (vmesh_morph.h, vmesh_morph_data.h; docs/formats/vmesh.md, "Coded morph
// atlas"): quantization, dequantization, the stored MRPD bytes and their decoding.
#include "verve/formats/vmesh_morph.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "verve/formats/bytes.h"
#include "verve/formats/half.h"
#include "verve/formats/vmesh_geometry.h"
#include "vmesh_coding.h"
#include "vmesh_morph_data.h"

namespace verve::vmesh {

namespace {

constexpr std::int32_t kMaxCode = 32767;

// The float delta of texel `i` of an Rgba32f atlas.
std::array<float, 3> float_texel(const MorphAtlas& atlas, std::uint64_t i) {
    std::array<float, 3> d{};
    std::memcpy(d.data(), atlas.texels.data() + i * 16, 12);
    return d;
}

// One texel to code: its atlas index and the base vector its angle is measured from.
struct Item {
    std::uint64_t texel = 0;
    std::array<float, 3> base{};
};

float decode_code(std::int32_t q, float step) {
    return static_cast<float>(q) * step;
}

// Codes of `d` with `step`: toward zero (positions), else to nearest; false when out of range.
bool code_of(const std::array<float, 3>& d, float step, bool toward_zero, std::array<std::int16_t, 3>& out) {
    for (std::size_t c = 0; c < 3; ++c) {
        if (d[c] == 0 || step == 0) {
            out[c] = 0;
            continue;
        }
        const double r = static_cast<double>(d[c]) / step;
        double q = toward_zero ? std::trunc(r) : std::nearbyint(r);
        if (!(std::abs(q) <= kMaxCode)) return false;
        // float32 rounding of the product may overshoot the float delta by an ulp: step back.
        if (toward_zero && std::abs(decode_code(static_cast<std::int32_t>(q), step)) > std::abs(d[c]))
            q -= q > 0 ? 1 : -1;
        out[c] = static_cast<std::int16_t>(q);
    }
    return true;
}

double euclid(const std::array<float, 3>& a, const std::array<float, 3>& b) {
    double s = 0;
    for (std::size_t c = 0; c < 3; ++c) s += (double{a[c]} - b[c]) * (double{a[c]} - b[c]);
    return std::sqrt(s);
}

std::uint32_t bits_of(std::int32_t max_abs) {
    return max_abs == 0 ? 0u : static_cast<std::uint32_t>(std::bit_width(static_cast<std::uint32_t>(max_abs))) + 1;
}

// The largest error of `items` coded with `step` (Euclidean, or degrees against the bases), or
// nullopt when a code is out of range. Writes the codes when `codes` is given.
std::optional<double> try_step(const MorphAtlas& atlas, const std::vector<Item>& items, float step, bool angles,
                               std::vector<std::int16_t>* codes, std::int32_t& max_abs) {
    double worst = 0;
    max_abs = 0;
    for (const Item& it : items) {
        const std::array<float, 3> d = float_texel(atlas, it.texel);
        std::array<std::int16_t, 3> q{};
        if (!code_of(d, step, !angles, q)) return std::nullopt;
        std::array<float, 3> stored{};
        for (std::size_t c = 0; c < 3; ++c) {
            stored[c] = decode_code(q[c], step);
            max_abs = std::max<std::int32_t>(max_abs, std::abs(std::int32_t{q[c]}));
        }
        if (angles) {
            std::array<float, 3> a{}, b{};
            for (std::size_t c = 0; c < 3; ++c) {
                a[c] = it.base[c] + d[c];
                b[c] = it.base[c] + stored[c];
            }
            worst = std::max(worst, angle_degrees(a, b));
        } else {
            worst = std::max(worst, euclid(d, stored));
        }
        if (codes)
            for (std::size_t c = 0; c < 3; ++c) (*codes)[it.texel * 3 + c] = q[c];
    }
    return worst;
}

std::array<float, 3> base_vector(const Submesh& s, std::size_t k, std::size_t v) {
    const auto& stream = s.attributes[static_cast<std::size_t>(k == 1 ? Attribute::Normal : Attribute::Tangent)];
    const std::size_t stride = k == 1 ? 3 : 4;
    if (stream.size() < (v + 1) * stride) return {0, 0, 0};
    return {stream[v * stride], stream[v * stride + 1], stream[v * stride + 2]};
}

// Bytes per coded element of a submesh: its texels' x, y, z codes, padded to 4 bytes.
std::size_t element_stride(std::uint32_t texels_per_vertex) {
    return (texels_per_vertex * 6 + 3) / 4 * 4;
}

}  // namespace

std::uint64_t packed_morph_texels(const std::vector<Submesh>& submeshes) {
    std::uint64_t total = 0;
    for (const Submesh& s : submeshes)
        total += std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
    return total;
}

std::optional<std::vector<MorphTargetError>> quantize_morph_atlas(Mesh& mesh, const MorphBudget& budget) {
    MorphAtlas& atlas = mesh.morph;
    if (atlas.encoding != MorphEncoding::Rgba32f || atlas.targets.empty()) return std::nullopt;
    // Items per target record and delta kind.
    std::vector<std::array<std::vector<Item>, 3>> items(atlas.targets.size());
    std::uint64_t cursor = 0;
    for (const Submesh& s : mesh.submeshes) {
        if (s.morph_target_count == 0) continue;
        if (s.morph_base_texel != cursor) return std::nullopt;  // not the canonical packing
        for (std::size_t t = 0; t < s.morph_target_count; ++t)
            for (std::size_t v = 0; v < s.vertex_count; ++v)
                for (std::size_t k = 0; k < s.morph_texels_per_vertex; ++k) {
                    const std::uint64_t i =
                        s.morph_base_texel + (t * s.vertex_count + v) * s.morph_texels_per_vertex + k;
                    items[s.morph_first_target + t][k].push_back(
                        {i, k == 0 ? std::array<float, 3>{} : base_vector(s, k, v)});
                }
        cursor += std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
    }
    std::vector<std::int16_t> codes(cursor * 3, 0);
    std::vector<std::array<float, 3>> steps(atlas.targets.size(), {0, 0, 0});
    std::vector<MorphTargetError> errors(atlas.targets.size());
    for (std::size_t r = 0; r < atlas.targets.size(); ++r) {
        for (std::size_t k = 0; k < 3; ++k) {
            const std::vector<Item>& list = items[r][k];
            const bool any = std::any_of(list.begin(), list.end(), [&](const Item& it) {
                const auto d = float_texel(atlas, it.texel);
                return d[0] != 0 || d[1] != 0 || d[2] != 0;
            });
            if (!any) continue;  // step 0, codes 0
            std::int32_t max_abs = 0;
            std::optional<double> err;
            float step = 0;
            if (k == 0) {
                const double scale = r < budget.record_scale.size() ? budget.record_scale[r] : 1.0;
                const double allowed = budget.position / scale;
                // A hair under allowed / sqrt(3): the float32 step never rounds up past the bound.
                step = static_cast<float>(allowed / std::sqrt(3.0) * (1 - 1e-6));
                if (!(step > 0) || !std::isfinite(step)) return std::nullopt;
                err = try_step(atlas, list, step, false, &codes, max_abs);
                if (!err || *err > allowed) return std::nullopt;
                errors[r].position = *err;
            } else {
                const double degrees = k == 1 ? budget.normal_degrees : budget.tangent_degrees;
                const double s0 = 2 * std::sin(degrees * 3.14159265358979323846 / 180) / std::sqrt(3.0);
                for (int i = 0; i <= 40 && !err; ++i) {
                    step = static_cast<float>(s0 * std::exp2(-0.5 * i));
                    auto e = try_step(atlas, list, step, true, nullptr, max_abs);
                    if (!e) break;  // codes out of range: a smaller step only makes them larger
                    if (*e <= degrees) err = e;
                }
                if (!err) return std::nullopt;
                try_step(atlas, list, step, true, &codes, max_abs);
                (k == 1 ? errors[r].normal_degrees : errors[r].tangent_degrees) = *err;
            }
            steps[r][k] = step;
            errors[r].bits[k] = bits_of(max_abs);
        }
    }
    atlas.encoding = MorphEncoding::Int16Meshopt;
    atlas.steps = std::move(steps);
    atlas.codes = std::move(codes);
    for (std::size_t r = 0; r < atlas.targets.size(); ++r)
        atlas.targets[r].max_error = static_cast<float>(errors[r].position);
    dequantize_morph_atlas(mesh);
    return errors;
}

void dequantize_morph_atlas(Mesh& mesh) {
    MorphAtlas& atlas = mesh.morph;
    atlas.texels.assign(std::size_t{atlas.width} * atlas.height * 16, 0);
    for (const Submesh& s : mesh.submeshes) {
        const std::size_t tpv = s.morph_texels_per_vertex;
        for (std::size_t t = 0; t < s.morph_target_count; ++t) {
            const std::array<float, 3>& step = atlas.steps[s.morph_first_target + t];
            for (std::size_t e = 0; e < std::size_t{s.vertex_count} * tpv; ++e) {
                const std::uint64_t i = s.morph_base_texel + t * s.vertex_count * tpv + e;
                float d[3];
                for (std::size_t c = 0; c < 3; ++c) d[c] = decode_code(atlas.codes[i * 3 + c], step[e % tpv]);
                std::memcpy(atlas.texels.data() + i * 16, d, 12);
            }
        }
    }
}

std::array<float, 3> morph_delta(const MorphAtlas& atlas, const Submesh& s, std::size_t t, std::size_t v,
                                 std::size_t k) {
    const std::uint64_t i = s.morph_base_texel + (t * s.vertex_count + v) * s.morph_texels_per_vertex + k;
    std::array<float, 3> d{};
    if (atlas.encoding == MorphEncoding::Rgba16f) {
        for (std::size_t c = 0; c < 3; ++c) {
            const std::uint8_t* p = &atlas.texels[i * 8 + c * 2];
            d[c] = fmt::half_to_float(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
        }
        return d;
    }
    return float_texel(atlas, i);
}

std::vector<std::uint8_t> store_morph_data(const Mesh& mesh) {
    const MorphAtlas& atlas = mesh.morph;
    if (atlas.encoding != MorphEncoding::Int16Meshopt) return atlas.texels;
    fmt::ByteWriter w;
    for (const auto& step : atlas.steps) w.f32s(step);
    std::vector<std::vector<std::uint8_t>> blocks;
    for (const Submesh& s : mesh.submeshes) {
        if (s.morph_target_count == 0) continue;
        const std::size_t stride = element_stride(s.morph_texels_per_vertex);
        const std::size_t count = std::size_t{s.morph_target_count} * s.vertex_count;
        std::vector<std::uint8_t> plain(count * stride, 0);
        for (std::size_t e = 0; e < count; ++e)
            for (std::size_t k = 0; k < s.morph_texels_per_vertex; ++k)
                for (std::size_t c = 0; c < 3; ++c) {
                    const auto q = static_cast<std::uint16_t>(
                        atlas.codes[(s.morph_base_texel + e * s.morph_texels_per_vertex + k) * 3 + c]);
                    plain[e * stride + k * 6 + c * 2] = static_cast<std::uint8_t>(q & 0xff);
                    plain[e * stride + k * 6 + c * 2 + 1] = static_cast<std::uint8_t>(q >> 8);
                }
        blocks.push_back(encode_vertices(plain, count, stride));
        w.u32(static_cast<std::uint32_t>(blocks.back().size()));
    }
    for (const auto& b : blocks) w.raw(b);
    return w.take();
}

fmt::Result<void> load_morph_data(Mesh& mesh, const fmt::ChunkView& mrpd, std::uint64_t mrph_offset) {
    using fmt::ErrorCode;
    using fmt::make_error;
    MorphAtlas& atlas = mesh.morph;
    if (atlas.encoding != MorphEncoding::Int16Meshopt) {
        atlas.texels.assign(mrpd.payload.begin(), mrpd.payload.end());
        return {};
    }
    if (mesh.minor_version < kMinorCodedMorph)
        return make_error(ErrorCode::BadValue, mrph_offset + 8,
                          "MRPH: the int16-meshopt encoding in a version 1." + std::to_string(mesh.minor_version) +
                              " file (it needs 1." + std::to_string(kMinorCodedMorph) + ")");
    std::uint64_t total = 0, morphed = 0;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        const Submesh& s = mesh.submeshes[i];
        if (s.morph_target_count == 0) continue;
        if (s.morph_texels_per_vertex != 2 && s.morph_texels_per_vertex != 3)
            return make_error(ErrorCode::BadValue, mrpd.offset,
                              "MRPD: submesh " + std::to_string(i) + " has " +
                                  std::to_string(s.morph_texels_per_vertex) + " morph texels per vertex (2 or 3)");
        if (std::uint64_t{s.morph_first_target} + s.morph_target_count > atlas.targets.size())
            return make_error(ErrorCode::BadReference, mrpd.offset,
                              "MRPD: submesh " + std::to_string(i) + "'s morph targets run past the target table");
        if (s.morph_base_texel != total)
            return make_error(ErrorCode::BadLayout, mrpd.offset,
                              "MRPD (int16-meshopt): submesh " + std::to_string(i) + "'s morph_base_texel " +
                                  std::to_string(s.morph_base_texel) + " is not the packed " + std::to_string(total));
        total += std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
        ++morphed;
    }
    if (atlas.width == 0 || total == 0 || atlas.height != (total + atlas.width - 1) / atlas.width)
        return make_error(ErrorCode::BadValue, mrph_offset,
                          "MRPH (int16-meshopt): a " + std::to_string(atlas.width) + " x " +
                              std::to_string(atlas.height) + " atlas for " + std::to_string(total) +
                              " texels (the rows they fill are required)");
    const std::uint64_t head = 12ull * atlas.targets.size() + 4 * morphed;
    if (mrpd.payload.size() < head)
        return make_error(ErrorCode::Truncated, mrpd.offset,
                          "MRPD (int16-meshopt) is " + std::to_string(mrpd.payload.size()) +
                              " bytes, its steps and sizes need " + std::to_string(head));
    fmt::ByteReader r(mrpd.payload);
    atlas.steps.assign(atlas.targets.size(), {0, 0, 0});
    for (std::size_t t = 0; t < atlas.targets.size(); ++t)
        for (std::size_t k = 0; k < 3; ++k) {
            const float step = r.f32();
            if (!std::isfinite(step) || !(step >= 0))
                return make_error(ErrorCode::BadValue, mrpd.offset + 12 * t + 4 * k,
                                  "MRPD: step " + std::to_string(k) + " of target " + std::to_string(t) +
                                      " is not a finite number >= 0");
            atlas.steps[t][k] = step;
        }
    std::vector<std::uint32_t> sizes(morphed);
    std::uint64_t end = head;
    std::size_t b = 0;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        const Submesh& s = mesh.submeshes[i];
        if (s.morph_target_count == 0) continue;
        const std::uint64_t field = mrpd.offset + 12 * atlas.targets.size() + 4 * b;
        sizes[b] = r.u32();
        if (sizes[b] == 0)
            return make_error(ErrorCode::BadValue, field, "MRPD: coded block " + std::to_string(b) + " is empty");
        // meshopt's vertex codec spends at least 2 header bits per 16 elements per byte lane, so a
        // valid coding is never smaller than 1/64 of its data: refuse before allocating anything.
        const std::uint64_t data =
            std::uint64_t{s.morph_target_count} * s.vertex_count * element_stride(s.morph_texels_per_vertex);
        if (data > 64ull * sizes[b])
            return make_error(ErrorCode::BadValue, field,
                              "MRPD: coded block " + std::to_string(b) + " of " + std::to_string(sizes[b]) +
                                  " bytes cannot hold submesh " + std::to_string(i) + "'s " + std::to_string(data) +
                                  " bytes of codes");
        end += sizes[b++];
    }
    if (end != mrpd.payload.size())
        return make_error(ErrorCode::BadLayout, mrpd.offset + 12 * atlas.targets.size(),
                          "MRPD: its coded blocks take " + std::to_string(end - head) + " bytes, but " +
                              std::to_string(mrpd.payload.size() - head) + " follow the sizes");
    atlas.codes.assign(total * 3, 0);
    std::uint64_t at = head;
    b = 0;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        const Submesh& s = mesh.submeshes[i];
        if (s.morph_target_count == 0) continue;
        const std::size_t tpv = s.morph_texels_per_vertex, stride = element_stride(s.morph_texels_per_vertex);
        const std::uint64_t count = std::uint64_t{s.morph_target_count} * s.vertex_count;
        const auto coded = mrpd.payload.subspan(at, sizes[b]);
        const std::string who = "MRPD offset " + std::to_string(at) + ": submesh " + std::to_string(i) +
                                "'s morph deltas (int16-meshopt, " + std::to_string(sizes[b]) + " bytes)";
        std::vector<std::uint8_t> plain;
        std::string why;
        if (!decode_vertices(coded, count, stride, plain, why))
            return make_error(ErrorCode::BadValue, mrpd.offset + at, who + ": " + why);
        for (std::uint64_t e = 0; e < count; ++e) {
            for (std::size_t p = tpv * 6; p < stride; ++p)
                if (plain[e * stride + p] != 0)
                    return make_error(ErrorCode::BadValue, mrpd.offset + at,
                                      who + ": element " + std::to_string(e) + " has non-zero padding");
            for (std::size_t k = 0; k < tpv * 3; ++k) {
                const auto q =
                    static_cast<std::int16_t>(plain[e * stride + 2 * k] | (plain[e * stride + 2 * k + 1] << 8));
                if (q == -32768)
                    return make_error(ErrorCode::BadValue, mrpd.offset + at,
                                      who + ": element " + std::to_string(e) + " holds the code -32768");
                atlas.codes[(s.morph_base_texel + e * tpv) * 3 + k] = q;
            }
        }
        at += sizes[b++];
    }
    dequantize_morph_atlas(mesh);
    return {};
}

std::string morph_coding_problem(const Mesh& mesh) {
    const MorphAtlas& atlas = mesh.morph;
    if (atlas.encoding != MorphEncoding::Int16Meshopt)
        return atlas.steps.empty() && atlas.codes.empty() ? "" : "steps and codes without the int16-meshopt encoding";
    if (mesh.minor_version < kMinorCodedMorph)
        return "the int16-meshopt encoding in a version 1." + std::to_string(mesh.minor_version) +
               " model (it needs 1." + std::to_string(kMinorCodedMorph) + ")";
    if (atlas.steps.size() != atlas.targets.size()) return "one step triple per target record is required";
    for (const auto& step : atlas.steps)
        for (float v : step)
            if (!std::isfinite(v) || !(v >= 0)) return "a step is not a finite number >= 0";
    std::uint64_t cursor = 0;
    for (const Submesh& s : mesh.submeshes) {
        if (s.morph_target_count == 0) continue;
        if (s.morph_base_texel != cursor) return "the morphed submeshes are not packed back to back from texel 0";
        cursor += std::uint64_t{s.morph_target_count} * s.vertex_count * s.morph_texels_per_vertex;
    }
    if (atlas.width == 0 || cursor == 0 || atlas.height != (cursor + atlas.width - 1) / atlas.width)
        return "the atlas is not the rows its texels fill";
    if (atlas.codes.size() != cursor * 3) return "the codes do not cover the morphed submeshes' texels";
    if (std::find(atlas.codes.begin(), atlas.codes.end(), std::int16_t{-32768}) != atlas.codes.end())
        return "a code is -32768";
    Mesh copy;
    MorphAtlas expect;
    expect.width = atlas.width;
    expect.height = atlas.height;
    expect.steps = atlas.steps;
    expect.codes = atlas.codes;
    std::swap(copy.morph, expect);
    // dequantize reads only the submeshes' morph fields: borrow them without copying the streams.
    for (const Submesh& s : mesh.submeshes) {
        Submesh m;
        m.vertex_count = s.vertex_count;
        m.morph_first_target = s.morph_first_target;
        m.morph_target_count = s.morph_target_count;
        m.morph_base_texel = s.morph_base_texel;
        m.morph_texels_per_vertex = s.morph_texels_per_vertex;
        copy.submeshes.push_back(std::move(m));
    }
    dequantize_morph_atlas(copy);
    if (copy.morph.texels != atlas.texels) return "the texels are not the decoded codes";
    return "";
}

}  // namespace verve::vmesh
