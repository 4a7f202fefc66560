// .venv: round trip and invariants.
#include <catch2/catch.hpp>

#include <bit>
#include <limits>

#include "repair_checksums.h"
#include "round_trip.h"
#include "samples.h"
#include "verve/formats/half.h"

using namespace verve;
using namespace verve::venv;

TEST_CASE("venv: write -> read -> write is byte-identical", "[venv]") {
    const Environment env = samples::sample_environment();
    const Environment back = samples::rewrite_identical(env, &venv::read);
    CHECK(back.fast);
    CHECK(back.levels.size() == 4);
    CHECK(back.levels[3].texels == env.levels[3].texels);
    CHECK(back.sh == env.sh);
    CHECK(back.dfg.texels == env.dfg.texels);
    CHECK(back.source.nan_count == 3);
}

TEST_CASE("venv: the DFG table is optional", "[venv]") {
    Environment env = samples::sample_environment();
    env.dfg = {};
    auto bytes = write(env);
    REQUIRE(bytes.ok());
    auto back = read(*bytes);
    REQUIRE(back.ok());
    CHECK(back->dfg.size == 0);
}

TEST_CASE("venv: invariants", "[venv]") {
    Environment env = samples::sample_environment();
    SECTION("no infinite texel") {
        env.levels[1].texels[0] = fmt::float_to_half(1e6f);  // overflows half
        CHECK(write(env).error().code == fmt::ErrorCode::BadValue);
    }
    SECTION("no negative radiance") {
        env.levels[0].texels[4] = fmt::float_to_half(-1.0f);
        CHECK(write(env).error().code == fmt::ErrorCode::BadValue);
    }
    SECTION("level sizes halve") {
        env.levels[2].size = 3;
        CHECK(write(env).error().code == fmt::ErrorCode::BadValue);
    }
    SECTION("roughness follows the mapping") {
        env.levels[1].roughness = 0.5f;
        CHECK(write(env).error().code == fmt::ErrorCode::BadValue);
    }
    SECTION("too many levels") {
        env.levels.push_back(env.levels.back());
        CHECK_FALSE(write(env).ok());
    }
    SECTION("finite SH") {
        env.sh[4][1] = std::numeric_limits<float>::infinity();
        CHECK(write(env).error().code == fmt::ErrorCode::BadValue);
    }
}

namespace {

// Byte offset of the ENVH payload in a written file.
std::size_t envh_offset(const std::vector<std::uint8_t>& bytes) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    REQUIRE(parsed.ok());
    return static_cast<std::size_t>(parsed->find(fmt::fourcc("ENVH"))->offset);
}

std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
    return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) | (std::uint32_t{b[at + 3]} << 24);
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// The same file as a 1.0 or 1.1 writer laid it out: minor `minor`, no ENVX chunk.
std::vector<std::uint8_t> as_older(const std::vector<std::uint8_t>& bytes, std::uint16_t minor) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    REQUIRE(parsed.ok());
    fmt::ContainerWriter w(kMagic, fmt::FormatVersion{kVersion.major, minor});
    for (const fmt::ChunkView& c : parsed->chunks)
        if (c.type != fmt::fourcc("ENVX")) w.add(c.type, std::vector<std::uint8_t>(c.payload.begin(), c.payload.end()));
    return w.finish();
}

std::size_t envx_offset(const std::vector<std::uint8_t>& bytes) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    REQUIRE(parsed.ok());
    return static_cast<std::size_t>(parsed->find(fmt::fourcc("ENVX"))->offset);
}

}  // namespace

TEST_CASE("venv 1.1: the radiance scale round trips, scale 1 is stored as 0", "[venv]") {
    Environment env = samples::sample_environment();
    auto plain = write(env);
    REQUIRE(plain.ok());
    CHECK((*plain)[6] == 2);  // minor version
    CHECK(u32_at(*plain, envh_offset(*plain) + 60) == 0);
    CHECK(read(*plain)->radiance_scale == 1.0f);
    env.radiance_scale = 32.0f;
    auto scaled = write(env);
    REQUIRE(scaled.ok());
    CHECK(u32_at(*scaled, envh_offset(*scaled) + 60) == std::bit_cast<std::uint32_t>(32.0f));
    auto back = read(*scaled);
    REQUIRE(back.ok());
    CHECK(back->radiance_scale == 32.0f);
    CHECK(back->minor_version == 2);
    CHECK(*write(*back) == *scaled);
}

TEST_CASE("venv 1.0 files are read with radiance scale 1, a scaled 1.1 file is not a valid 1.0 file", "[venv]") {
    Environment env = samples::sample_environment();
    auto bytes = as_older(*write(env), 0);  // the 1.0 layout: 1.1's with a zero reserved field
    auto old = read(bytes);
    INFO((old.ok() ? "" : old.error().message));
    REQUIRE(old.ok());
    CHECK(old->minor_version == 0);
    CHECK(old->radiance_scale == 1.0f);
    CHECK(old->levels[3].texels == env.levels[3].texels);
    // What 1.0 and 1.1 files hold: footprint means, a Smith-Schlick DFG table.
    CHECK(old->level_texels == LevelTexels::FootprintMean);
    CHECK(old->dfg_geometry == DfgGeometry::SmithSchlick);

    env.radiance_scale = 4.0f;
    auto scaled = as_older(*write(env), 0);
    auto rejected = read(scaled);
    REQUIRE_FALSE(rejected.ok());
    CHECK(rejected.error().code == fmt::ErrorCode::BadValue);
    CHECK(rejected.error().offset == envh_offset(scaled) + 60);
    auto scaled11 = read(as_older(*write(env), 1));
    REQUIRE(scaled11.ok());
    CHECK(scaled11->radiance_scale == 4.0f);
    CHECK(scaled11->minor_version == 1);
}

TEST_CASE("venv 1.2: ENVX records the smallest face, the texel meaning and the DFG term", "[venv]") {
    Environment env = samples::sample_environment();
    auto bytes = *write(env);
    const std::size_t x = envx_offset(bytes);
    CHECK(u32_at(bytes, x) == min_face_size(env));
    CHECK(u32_at(bytes, x + 4) == 1);  // centre_value
    CHECK(u32_at(bytes, x + 8) == 2);  // height_correlated_smith
    auto back = read(bytes);
    REQUIRE(back.ok());
    CHECK(back->level_texels == LevelTexels::CentreValue);
    CHECK(back->dfg_geometry == DfgGeometry::HeightCorrelatedSmith);
    CHECK(max_lod(*back) == float(env.levels.size() - 1));
    // A chain that stops above 1 x 1 (the default 16^2 of gen_demo_hdr) is valid.
    Environment shortened = env;
    shortened.levels.pop_back();
    for (std::size_t i = 0; i < shortened.levels.size(); ++i)
        shortened.levels[i].roughness = float(i) / float(shortened.levels.size() - 1);
    auto short_back = read(*write(shortened));
    REQUIRE(short_back.ok());
    CHECK(min_face_size(*short_back) == env.face_size >> (shortened.levels.size() - 1));
    CHECK(max_lod(*short_back) == float(shortened.levels.size() - 1));
    SECTION("a wrong min_face_size") {
        put_u32(bytes, x, min_face_size(env) * 2);
        samples::repair_checksums(bytes);
        auto r = read(bytes);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().offset == x);
    }
    SECTION("unknown enums and a non-zero reserved field") {
        for (const std::size_t field : {std::size_t{4}, std::size_t{8}, std::size_t{12}}) {
            auto b = bytes;
            put_u32(b, x + field, 7);
            samples::repair_checksums(b);
            auto r = read(b);
            REQUIRE_FALSE(r.ok());
            CHECK(r.error().code == fmt::ErrorCode::BadValue);
            CHECK(r.error().offset == x + field);
        }
    }
    SECTION("a 1.2 file without ENVX, a 1.1 file with it") {
        auto no_envx = as_older(bytes, 2);
        CHECK(read(no_envx).error().code == fmt::ErrorCode::MissingChunk);
        auto b = bytes;
        b[6] = 1;
        samples::repair_checksums(b);
        CHECK_FALSE(read(b).ok());
    }
}

TEST_CASE("venv: invalid radiance scales", "[venv]") {
    Environment env = samples::sample_environment();
    for (const float bad :
         {0.0f, -0.0f, -2.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1e35f}) {
        INFO(bad);
        env.radiance_scale = bad;
        CHECK(write(env).error().code == fmt::ErrorCode::BadValue);
    }
    // In a file: 1 written as 1.0f instead of 0 (not canonical), and a negative scale.
    env.radiance_scale = 1.0f;
    for (const float stored : {1.0f, -8.0f}) {
        auto bytes = *write(env);
        put_u32(bytes, envh_offset(bytes) + 60, std::bit_cast<std::uint32_t>(stored));
        samples::repair_checksums(bytes);
        auto r = read(bytes);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().code == fmt::ErrorCode::BadValue);
    }
}
