// .venv reader and writer (docs/formats/venv.md).
#include "verve/formats/venv.h"

#include <bit>
#include <cmath>
#include <string>

#include "venv_layout.h"
#include "verve/formats/bytes.h"
#include "verve/formats/half.h"

namespace verve::venv {

namespace {

using fmt::ErrorCode;
using fmt::make_error;

constexpr std::uint32_t kFlagFast = 1;

std::uint32_t max_levels(std::uint32_t face) {
    std::uint32_t n = 1;
    for (; face > 1; face >>= 1) ++n;
    return n;
}

// Error offsets for validate(): where each part lives in the file (0 for a model not yet written).
struct Where {
    std::uint64_t header = 0, extension = 0, levels = 0, spec = 0, sh = 0, dfg = 0;
};

fmt::Result<void> validate_at(const Environment& env, const Where& at) {
    if (env.face_size == 0 || env.face_size > kMaxFaceSize)
        return make_error(
            ErrorCode::BadValue, at.header,
            "face size " + std::to_string(env.face_size) + " is outside 1.." + std::to_string(kMaxFaceSize));
    if (env.mapping != RoughnessMapping::Linear)
        return make_error(ErrorCode::BadValue, at.header + 12, "unknown roughness mapping");
    if (env.level_texels != LevelTexels::FootprintMean && env.level_texels != LevelTexels::CentreValue)
        return make_error(ErrorCode::BadValue, at.extension + 4, "unknown level texel meaning");
    if (env.dfg_geometry != DfgGeometry::SmithSchlick && env.dfg_geometry != DfgGeometry::HeightCorrelatedSmith)
        return make_error(ErrorCode::BadValue, at.extension + 8, "unknown DFG geometry term");
    if (env.sh_convention != ShConvention::LambertRadiance)
        return make_error(ErrorCode::BadValue, at.header + 16, "unknown SH convention");
    if (!std::isfinite(env.sh_window) || env.sh_window < 0)
        return make_error(ErrorCode::BadValue, at.header + 20, "SH window is negative or not finite");
    if (!(env.radiance_scale > 0) || !std::isfinite(env.radiance_scale * fmt::kHalfMax))
        return make_error(ErrorCode::BadValue, at.header + 60,
                          "radiance scale " + std::to_string(env.radiance_scale) +
                              " is not positive, or 65504 times it is not a finite float");
    const SourceStats& s = env.source;
    if (!std::isfinite(s.max_luminance) || !std::isfinite(s.mean_luminance) || !std::isfinite(s.clamp_luminance) ||
        s.max_luminance < 0 || s.mean_luminance < 0 || s.clamp_luminance < 0)
        return make_error(ErrorCode::BadValue, at.header + 44, "source statistics are negative or not finite");
    const std::size_t n = env.levels.size();
    if (n == 0 || n > max_levels(env.face_size))
        return make_error(ErrorCode::BadValue, at.header + 4,
                          std::to_string(n) + " levels for face size " + std::to_string(env.face_size));
    std::uint64_t texel_at = at.spec;
    for (std::size_t i = 0; i < n; ++i) {
        const Level& level = env.levels[i];
        const std::uint64_t rec = at.levels + i * kLevelRecordSize;
        const std::string who = "level " + std::to_string(i);
        if (level.size != std::max(1u, env.face_size >> i))
            return make_error(ErrorCode::BadValue, rec,
                              who + " has size " + std::to_string(level.size) + ", expected " +
                                  std::to_string(std::max(1u, env.face_size >> i)));
        const float want = n == 1 ? 0.0f : static_cast<float>(i) / static_cast<float>(n - 1);
        if (!(std::fabs(level.roughness - want) <= 1e-6f))
            return make_error(ErrorCode::BadValue, rec + 4,
                              who + " roughness " + std::to_string(level.roughness) +
                                  " does not follow the linear mapping (" + std::to_string(want) + ")");
        const std::uint64_t count = kFaceCount * std::uint64_t{level.size} * level.size * 4;
        if (level.texels.size() != count)
            return make_error(
                ErrorCode::BadValue, rec,
                who + " holds " + std::to_string(level.texels.size()) + " halves, expected " + std::to_string(count));
        // Radiance is finite and non-negative (-0 is allowed: it is zero): exponent bits not all
        // set, and no sign bit on a non-zero value. A branch-free test first, the position only
        // when there is one. The flag is 16 bits wide like the texels, so that the loop vectorises
        // in 16-bit lanes (a size_t count took ~4 instructions a texel: 6.7 M for a 256^2 chain).
        std::uint16_t bad = 0;
        for (const std::uint16_t h : level.texels)
            bad |= static_cast<std::uint16_t>(((h & 0x7c00) == 0x7c00) | (h > 0x8000));
        for (std::size_t k = 0; bad > 0 && k < level.texels.size(); ++k) {
            const std::uint16_t h = level.texels[k];
            if (!fmt::half_is_finite(h) || ((h & 0x8000) && (h & 0x7fff)))
                return make_error(ErrorCode::BadValue, texel_at + 2 * k,
                                  who + " holds a negative, infinite or NaN texel");
        }
        texel_at += count * 2;
    }
    for (std::size_t i = 0; i < 9; ++i)
        for (float c : env.sh[i])
            if (!std::isfinite(c))
                return make_error(ErrorCode::BadValue, at.sh + 12 * i,
                                  "SH coefficient " + std::to_string(i) + " is not finite");
    if (env.dfg.size > 1024) return make_error(ErrorCode::BadValue, at.header, "DFG table size is larger than 1024");
    if (env.dfg.texels.size() != std::uint64_t{env.dfg.size} * env.dfg.size * 2)
        return make_error(ErrorCode::BadValue, at.dfg, "DFG table has the wrong number of texels");
    for (std::size_t k = 0; k < env.dfg.texels.size(); ++k)
        if (!fmt::half_is_finite(env.dfg.texels[k]))
            return make_error(ErrorCode::BadValue, at.dfg + 2 * k, "DFG table holds Inf or NaN");
    return {};
}

}  // namespace

std::string_view roughness_mapping_name(RoughnessMapping m) {
    return m == RoughnessMapping::Linear ? "linear" : "unknown";
}
std::string_view level_texels_name(LevelTexels t) {
    switch (t) {
        case LevelTexels::FootprintMean: return "footprint_mean";
        case LevelTexels::CentreValue: return "centre_value";
    }
    return "unknown";
}
std::string_view dfg_geometry_name(DfgGeometry g) {
    switch (g) {
        case DfgGeometry::SmithSchlick: return "smith_schlick";
        case DfgGeometry::HeightCorrelatedSmith: return "height_correlated_smith";
    }
    return "unknown";
}

std::uint32_t min_face_size(const Environment& env) {
    if (env.levels.empty()) return env.face_size;
    const std::size_t shift = env.levels.size() - 1;
    return shift >= 32 ? 1u : std::max(1u, env.face_size >> shift);
}

float max_lod(const Environment& env) {
    return env.levels.size() > 1 ? static_cast<float>(env.levels.size() - 1) : 0.0f;
}
std::string_view sh_convention_name(ShConvention c) {
    return c == ShConvention::LambertRadiance ? "lambert_radiance" : "unknown";
}

fmt::Result<void> validate(const Environment& env) {
    return validate_at(env, Where{});
}

fmt::Result<std::vector<std::uint8_t>> write(const Environment& env) {
    if (auto ok = validate(env); !ok) return ok.error();
    fmt::ContainerWriter file(kMagic, kVersion);
    fmt::ByteWriter h;
    h.u32(env.face_size);
    h.u32(static_cast<std::uint32_t>(env.levels.size()));
    h.u32(env.fast ? kFlagFast : 0);
    h.u32(static_cast<std::uint32_t>(env.mapping));
    h.u32(static_cast<std::uint32_t>(env.sh_convention));
    h.f32(env.sh_window);
    h.u32(env.source.width);
    h.u32(env.source.height);
    h.u32(env.source.nan_count);
    h.u32(env.source.inf_count);
    h.u32(env.source.negative_count);
    h.f32(env.source.max_luminance);
    h.f32(env.source.mean_luminance);
    h.f32(env.source.clamp_luminance);
    h.u32(env.dfg.size);
    // Scale 1 is stored as 0, the 1.0 reserved value: a 1.0 reader reads an unscaled file as
    // before and rejects a scaled one (non-zero reserved field) instead of showing it darker.
    h.f32(env.radiance_scale == 1.0f ? 0.0f : env.radiance_scale);
    file.add(kEnvh, h.take());
    fmt::ByteWriter x;  // ENVX (1.2)
    x.u32(min_face_size(env));
    x.u32(static_cast<std::uint32_t>(env.level_texels));
    x.u32(static_cast<std::uint32_t>(env.dfg_geometry));
    x.u32(0);  // reserved
    file.add(kEnvx, x.take());

    fmt::ByteWriter lv;
    std::size_t halves = 0;
    for (const Level& level : env.levels) {
        lv.u32(level.size);
        lv.f32(level.roughness);
        lv.u32(level.samples);
        lv.u32(0);
        halves += level.texels.size();
    }
    // SPEC: the halves little-endian, copied in bulk (most of the file), appended to reserved
    // space rather than into a zero-filled buffer (the zeroing was a serial pass as long as the copy).
    std::vector<std::uint8_t> spec;
    spec.reserve(halves * 2);
    for (const Level& level : env.levels) {
        if constexpr (std::endian::native == std::endian::little) {
            const auto* bytes = reinterpret_cast<const std::uint8_t*>(level.texels.data());
            spec.insert(spec.end(), bytes, bytes + level.texels.size() * 2);
        } else {
            for (const std::uint16_t t : level.texels) {
                spec.push_back(static_cast<std::uint8_t>(t));
                spec.push_back(static_cast<std::uint8_t>(t >> 8));
            }
        }
    }
    file.add(kLvls, lv.take());
    file.add(kSpec, std::move(spec));
    fmt::ByteWriter sh;
    for (const auto& c : env.sh) sh.f32s(c);
    file.add(kShir, sh.take());
    if (env.dfg.size > 0) {
        fmt::ByteWriter dfg;
        for (std::uint16_t t : env.dfg.texels) dfg.u16(t);
        file.add(kDfgl, dfg.take());
    }
    return file.finish();
}

fmt::Result<Environment> read(std::span<const std::uint8_t> bytes) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    if (!parsed) return parsed.error();
    if (auto ok = fmt::check_chunk_rules(*parsed, kRules, kVersion.minor); !ok) return ok.error();
    const fmt::ChunkView& envh = *parsed->find(kEnvh);
    const fmt::ChunkView& lvls = *parsed->find(kLvls);
    const fmt::ChunkView& spec = *parsed->find(kSpec);
    const fmt::ChunkView& shir = *parsed->find(kShir);
    const fmt::ChunkView* dfgl = parsed->find(kDfgl);
    Where where{envh.offset, 0, lvls.offset, spec.offset, shir.offset, dfgl ? dfgl->offset : 0};

    if (envh.payload.size() != kHeaderRecordSize)
        return make_error(ErrorCode::BadLayout, envh.offset,
                          "ENVH must be " + std::to_string(kHeaderRecordSize) + " bytes");
    const std::uint16_t minor = parsed->version.minor;
    const fmt::ChunkView* envx = parsed->find(kEnvx);
    if (minor >= 2 && !envx)
        return make_error(ErrorCode::MissingChunk, 8, "required chunk ENVX is missing (a 1.2 file)");
    if (minor < 2 && envx) return make_error(ErrorCode::BadLayout, envx->offset, "ENVX in a 1.0 or 1.1 file");
    if (envx && envx->payload.size() != kExtensionRecordSize)
        return make_error(ErrorCode::BadLayout, envx->offset,
                          "ENVX must be " + std::to_string(kExtensionRecordSize) + " bytes");
    Environment env;
    where.extension = envx ? envx->offset : 0;
    fmt::ByteReader h(envh.payload);
    env.face_size = h.u32();
    const std::uint32_t level_count = h.u32();
    const std::uint32_t flags = h.u32();
    env.mapping = static_cast<RoughnessMapping>(h.u32());
    env.sh_convention = static_cast<ShConvention>(h.u32());
    env.sh_window = h.f32();
    env.source.width = h.u32();
    env.source.height = h.u32();
    env.source.nan_count = h.u32();
    env.source.inf_count = h.u32();
    env.source.negative_count = h.u32();
    env.source.max_luminance = h.f32();
    env.source.mean_luminance = h.f32();
    env.source.clamp_luminance = h.f32();
    env.dfg.size = h.u32();
    env.minor_version = parsed->version.minor;
    const float scale = h.f32();
    if (env.minor_version == 0 && std::bit_cast<std::uint32_t>(scale) != 0)
        return make_error(ErrorCode::BadValue, envh.offset + 60, "ENVH reserved field is not zero (a 1.0 file)");
    // 1.1: 0 means 1, and 1 itself is written as 0 (one encoding per value: the canonical form).
    if (std::bit_cast<std::uint32_t>(scale) != 0 && scale == 1.0f)
        return make_error(ErrorCode::BadValue, envh.offset + 60, "radiance scale 1 must be stored as 0");
    env.radiance_scale = std::bit_cast<std::uint32_t>(scale) == 0 ? 1.0f : scale;
    std::uint32_t stored_min_face = 0;
    if (envx) {
        fmt::ByteReader x(envx->payload);
        stored_min_face = x.u32();
        env.level_texels = static_cast<LevelTexels>(x.u32());
        env.dfg_geometry = static_cast<DfgGeometry>(x.u32());
        if (x.u32() != 0) return make_error(ErrorCode::BadValue, envx->offset + 12, "ENVX reserved field is not zero");
    } else {
        env.level_texels = LevelTexels::FootprintMean;
        env.dfg_geometry = DfgGeometry::SmithSchlick;
    }
    if ((flags & ~kFlagFast) != 0) return make_error(ErrorCode::BadValue, envh.offset + 8, "unknown ENVH flags");
    env.fast = (flags & kFlagFast) != 0;
    if (env.face_size == 0 || env.face_size > kMaxFaceSize || level_count == 0 ||
        level_count > max_levels(env.face_size))
        return make_error(
            ErrorCode::BadValue, envh.offset,
            "face size " + std::to_string(env.face_size) + " with " + std::to_string(level_count) + " levels");
    if (lvls.payload.size() != std::uint64_t{level_count} * kLevelRecordSize)
        return make_error(ErrorCode::BadLayout, lvls.offset, "LVLS does not hold one record per level");
    fmt::ByteReader lr(lvls.payload);
    std::uint64_t spec_halves = 0;
    for (std::uint32_t i = 0; i < level_count; ++i) {
        Level level;
        level.size = lr.u32();
        level.roughness = lr.f32();
        level.samples = lr.u32();
        if (lr.u32() != 0)
            return make_error(ErrorCode::BadValue, lvls.offset + i * kLevelRecordSize + 12,
                              "level reserved field is not zero");
        if (level.size != std::max(1u, env.face_size >> i))
            return make_error(ErrorCode::BadValue, lvls.offset + i * kLevelRecordSize,
                              "level " + std::to_string(i) + " has size " + std::to_string(level.size));
        spec_halves += kFaceCount * std::uint64_t{level.size} * level.size * 4;
        env.levels.push_back(level);
    }
    if (envx && stored_min_face != min_face_size(env))
        return make_error(ErrorCode::BadValue, envx->offset,
                          "min_face_size " + std::to_string(stored_min_face) + " does not match the " +
                              std::to_string(level_count) + " levels of a " + std::to_string(env.face_size) +
                              "^2 chain (" + std::to_string(min_face_size(env)) + ")");
    if (spec.payload.size() != spec_halves * 2)
        return make_error(ErrorCode::BadLayout, spec.offset,
                          "SPEC is " + std::to_string(spec.payload.size()) + " bytes, the levels need " +
                              std::to_string(spec_halves * 2));
    fmt::ByteReader sr(spec.payload);
    for (Level& level : env.levels) {
        level.texels.resize(kFaceCount * std::size_t{level.size} * level.size * 4);
        for (auto& t : level.texels) t = sr.u16();
    }
    if (shir.payload.size() != kShRecordSize)
        return make_error(ErrorCode::BadLayout, shir.offset,
                          "SHIR must be " + std::to_string(kShRecordSize) + " bytes");
    fmt::ByteReader shr(shir.payload);
    for (auto& c : env.sh) c = shr.f32s<3>();
    if ((env.dfg.size == 0) != (dfgl == nullptr))
        return make_error(ErrorCode::MissingChunk, envh.offset + 56, "DFG size and the DFGL chunk disagree");
    if (dfgl) {
        if (env.dfg.size > 1024 || dfgl->payload.size() != std::uint64_t{env.dfg.size} * env.dfg.size * 4)
            return make_error(ErrorCode::BadLayout, dfgl->offset, "DFGL size does not match the DFG table size");
        fmt::ByteReader dr(dfgl->payload);
        env.dfg.texels.resize(std::size_t{env.dfg.size} * env.dfg.size * 2);
        for (auto& t : env.dfg.texels) t = dr.u16();
    }
    if (auto ok = validate_at(env, where); !ok) return ok.error();
    return env;
}

}  // namespace verve::venv
