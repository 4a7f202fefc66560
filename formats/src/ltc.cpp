// ltc.bin reader and writer (docs/formats/ltc.md).
#include "verve/formats/ltc.h"

#include <cmath>
#include <string>

#include "ltc_layout.h"
#include "verve/formats/bytes.h"
#include "verve/formats/half.h"

namespace verve::ltc {

namespace {

using fmt::ErrorCode;
using fmt::make_error;

struct Where {
    std::uint64_t header = 0, ltc1 = 0, ltc2 = 0, stats = 0;
};

std::size_t value_bytes(Encoding e) {
    return e == Encoding::Float16 ? 2 : 4;
}

fmt::Result<void> validate_at(const Tables& t, const Where& at) {
    if (t.size < 2 || t.size > kMaxSize)
        return make_error(ErrorCode::BadValue, at.header,
                          "table size " + std::to_string(t.size) + " is outside 2.." + std::to_string(kMaxSize));
    if (t.encoding != Encoding::Float32 && t.encoding != Encoding::Float16)
        return make_error(ErrorCode::BadValue, at.header + 4, "unknown encoding");
    if (t.roughness_axis != RoughnessAxis::PerceptualRoughness || t.theta_axis != ThetaAxis::SqrtOneMinusCos ||
        t.ltc1_layout != Ltc1Layout::InverseM00M20M02M22 || t.ltc2_layout != Ltc2Layout::MagnitudeFresnelFormFactor)
        return make_error(ErrorCode::BadValue, at.header + 8, "unknown axis or channel layout");
    if (!std::isfinite(t.min_alpha) || t.min_alpha < 0 || t.min_alpha > 1 || !std::isfinite(t.max_theta_deg) ||
        t.max_theta_deg <= 0 || t.max_theta_deg > 90)
        return make_error(ErrorCode::BadValue, at.header + 24, "clamps are outside their domain");
    const std::size_t cells = std::size_t{t.size} * t.size;
    if (t.ltc1.size() != cells || t.ltc2.size() != cells)
        return make_error(ErrorCode::BadValue, at.ltc1, "tables do not hold N x N texels");
    const std::size_t vb = value_bytes(t.encoding);
    for (std::size_t i = 0; i < cells; ++i) {
        const auto& m = t.ltc1[i];
        for (float v : m)
            if (!std::isfinite(v))
                return make_error(ErrorCode::BadValue, at.ltc1 + i * 4 * vb,
                                  "ltc1 texel " + std::to_string(i) + " is not finite");
        // Inverse matrix [[m00 0 m02] [0 1 0] [m20 0 m22]]: its determinant must be positive.
        if (!(double(m[0]) * m[3] - double(m[1]) * m[2] > 0))
            return make_error(ErrorCode::BadValue, at.ltc1 + i * 4 * vb,
                              "ltc1 texel " + std::to_string(i) + " has a non-positive determinant");
        for (float v : t.ltc2[i])
            if (!std::isfinite(v))
                return make_error(ErrorCode::BadValue, at.ltc2 + i * 4 * vb,
                                  "ltc2 texel " + std::to_string(i) + " is not finite");
    }
    if (!t.stats.empty() && t.stats.size() != cells)
        return make_error(ErrorCode::BadValue, at.stats, "statistics do not hold one record per cell");
    for (std::size_t i = 0; i < t.stats.size(); ++i) {
        const CellStats& s = t.stats[i];
        for (float v : {s.lobe_error_node, s.lobe_error_mid, s.magnitude_error, s.horizon_energy})
            if (!std::isfinite(v) || v < 0)
                return make_error(ErrorCode::BadValue, at.stats + i * kCellStatsRecordSize,
                                  "statistics of cell " + std::to_string(i) + " are negative or not finite");
    }
    return {};
}

void put_table(fmt::ByteWriter& w, const std::vector<std::array<float, 4>>& table, Encoding e) {
    for (const auto& texel : table)
        for (float v : texel) {
            if (e == Encoding::Float16)
                w.u16(fmt::float_to_half(v));
            else
                w.f32(v);
        }
}

fmt::Result<std::vector<std::array<float, 4>>> get_table(const fmt::ChunkView& chunk, std::size_t cells, Encoding e) {
    if (chunk.payload.size() != cells * 4 * value_bytes(e))
        return make_error(ErrorCode::BadLayout, chunk.offset,
                          "chunk " + fmt::fourcc_string(chunk.type) + " does not hold N x N texels");
    fmt::ByteReader r(chunk.payload);
    std::vector<std::array<float, 4>> out(cells);
    for (auto& texel : out)
        for (float& v : texel) v = e == Encoding::Float16 ? fmt::half_to_float(r.u16()) : r.f32();
    return out;
}

}  // namespace

std::string_view encoding_name(Encoding e) {
    return e == Encoding::Float16 ? "float16" : "float32";
}
std::string_view roughness_axis_name(RoughnessAxis) {
    return "perceptual_roughness";
}
std::string_view theta_axis_name(ThetaAxis) {
    return "sqrt_one_minus_cos_theta";
}
std::array<std::string_view, 4> ltc1_channel_names(Ltc1Layout) {
    return {"m00", "m20", "m02", "m22"};
}
std::array<std::string_view, 4> ltc2_channel_names(Ltc2Layout) {
    return {"magnitude", "fresnel", "form_factor", "zero"};
}

fmt::Result<void> validate(const Tables& t) {
    return validate_at(t, Where{});
}

fmt::Result<std::vector<std::uint8_t>> write(const Tables& t) {
    if (auto ok = validate(t); !ok) return ok.error();
    // Half storage rounds; the rounded table must still be valid (finite, det > 0).
    if (t.encoding == Encoding::Float16) {
        Tables rounded = t;
        for (auto* table : {&rounded.ltc1, &rounded.ltc2})
            for (auto& texel : *table)
                for (float& v : texel) v = fmt::half_to_float(fmt::float_to_half(v));
        if (auto ok = validate(rounded); !ok) return ok.error();
    }
    fmt::ContainerWriter file(kMagic, kVersion);
    fmt::ByteWriter h;
    h.u32(t.size);
    h.u32(static_cast<std::uint32_t>(t.encoding));
    h.u32(static_cast<std::uint32_t>(t.roughness_axis));
    h.u32(static_cast<std::uint32_t>(t.theta_axis));
    h.u32(static_cast<std::uint32_t>(t.ltc1_layout));
    h.u32(static_cast<std::uint32_t>(t.ltc2_layout));
    h.f32(t.min_alpha);
    h.f32(t.max_theta_deg);
    file.add(kLtch, h.take());
    fmt::ByteWriter w1, w2;
    put_table(w1, t.ltc1, t.encoding);
    put_table(w2, t.ltc2, t.encoding);
    file.add(kLtc1, w1.take());
    file.add(kLtc2, w2.take());
    if (!t.stats.empty()) {
        fmt::ByteWriter s;
        for (const CellStats& c : t.stats) {
            s.f32(c.lobe_error_node);
            s.f32(c.lobe_error_mid);
            s.f32(c.magnitude_error);
            s.f32(c.horizon_energy);
        }
        file.add(kLtcs, s.take());
    }
    return file.finish();
}

fmt::Result<Tables> read(std::span<const std::uint8_t> bytes) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    if (!parsed) return parsed.error();
    if (auto ok = fmt::check_chunk_rules(*parsed, kRules, kVersion.minor); !ok) return ok.error();
    const fmt::ChunkView& ltch = *parsed->find(kLtch);
    const fmt::ChunkView& c1 = *parsed->find(kLtc1);
    const fmt::ChunkView& c2 = *parsed->find(kLtc2);
    const fmt::ChunkView* cs = parsed->find(kLtcs);
    if (ltch.payload.size() != kHeaderRecordSize)
        return make_error(ErrorCode::BadLayout, ltch.offset,
                          "LTCH must be " + std::to_string(kHeaderRecordSize) + " bytes");
    Tables t;
    fmt::ByteReader h(ltch.payload);
    t.size = h.u32();
    t.encoding = static_cast<Encoding>(h.u32());
    t.roughness_axis = static_cast<RoughnessAxis>(h.u32());
    t.theta_axis = static_cast<ThetaAxis>(h.u32());
    t.ltc1_layout = static_cast<Ltc1Layout>(h.u32());
    t.ltc2_layout = static_cast<Ltc2Layout>(h.u32());
    t.min_alpha = h.f32();
    t.max_theta_deg = h.f32();
    if (t.size < 2 || t.size > kMaxSize)
        return make_error(ErrorCode::BadValue, ltch.offset,
                          "table size " + std::to_string(t.size) + " is outside 2.." + std::to_string(kMaxSize));
    if (t.encoding != Encoding::Float32 && t.encoding != Encoding::Float16)
        return make_error(ErrorCode::BadValue, ltch.offset + 4, "unknown encoding");
    const std::size_t cells = std::size_t{t.size} * t.size;
    auto t1 = get_table(c1, cells, t.encoding);
    if (!t1) return t1.error();
    auto t2 = get_table(c2, cells, t.encoding);
    if (!t2) return t2.error();
    t.ltc1 = std::move(*t1);
    t.ltc2 = std::move(*t2);
    if (cs) {
        if (cs->payload.size() != cells * kCellStatsRecordSize)
            return make_error(ErrorCode::BadLayout, cs->offset, "LTCS does not hold one record per cell");
        fmt::ByteReader r(cs->payload);
        t.stats.resize(cells);
        for (CellStats& s : t.stats) {
            s.lobe_error_node = r.f32();
            s.lobe_error_mid = r.f32();
            s.magnitude_error = r.f32();
            s.horizon_energy = r.f32();
        }
    }
    if (auto ok = validate_at(t, Where{ltch.offset, c1.offset, c2.offset, cs ? cs->offset : 0}); !ok) return ok.error();
    return t;
}

}  // namespace verve::ltc
