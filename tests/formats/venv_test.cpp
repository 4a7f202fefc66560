// .venv: round trip and invariants.
#include <catch2/catch.hpp>

#include <bit>
#include <limits>

#include "repair_checksums.h"
#include "samples.h"
#include "verve/formats/half.h"

using namespace verve;
using namespace verve::venv;

TEST_CASE("venv: write -> read -> write is byte-identical", "[venv]") {
    const Environment env = samples::sample_environment();
    auto first = write(env);
    REQUIRE(first.ok());
    auto back = read(*first);
    INFO((back.ok() ? "" : back.error().message));
    REQUIRE(back.ok());
    auto second = write(*back);
    REQUIRE(second.ok());
    CHECK(*second == *first);
    CHECK(back->fast);
    CHECK(back->levels.size() == 4);
    CHECK(back->levels[3].texels == env.levels[3].texels);
    CHECK(back->sh == env.sh);
    CHECK(back->dfg.texels == env.dfg.texels);
    CHECK(back->source.nan_count == 3);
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

}  // namespace

TEST_CASE("venv 1.1: the radiance scale round trips, scale 1 is stored as 0", "[venv]") {
    Environment env = samples::sample_environment();
    auto plain = write(env);
    REQUIRE(plain.ok());
    CHECK((*plain)[6] == 1);  // minor version
    CHECK(u32_at(*plain, envh_offset(*plain) + 60) == 0);
    CHECK(read(*plain)->radiance_scale == 1.0f);
    env.radiance_scale = 32.0f;
    auto scaled = write(env);
    REQUIRE(scaled.ok());
    CHECK(u32_at(*scaled, envh_offset(*scaled) + 60) == std::bit_cast<std::uint32_t>(32.0f));
    auto back = read(*scaled);
    REQUIRE(back.ok());
    CHECK(back->radiance_scale == 32.0f);
    CHECK(back->minor_version == 1);
    CHECK(*write(*back) == *scaled);
}

TEST_CASE("venv 1.0 files are read with radiance scale 1, a scaled 1.1 file is not a valid 1.0 file", "[venv]") {
    Environment env = samples::sample_environment();
    auto bytes = *write(env);
    bytes[6] = 0;  // minor 0: a 1.0 file (the 1.0 layout is the 1.1 one with a zero reserved field)
    samples::repair_checksums(bytes);
    auto old = read(bytes);
    INFO((old.ok() ? "" : old.error().message));
    REQUIRE(old.ok());
    CHECK(old->minor_version == 0);
    CHECK(old->radiance_scale == 1.0f);
    CHECK(old->levels[3].texels == env.levels[3].texels);

    env.radiance_scale = 4.0f;
    auto scaled = *write(env);
    scaled[6] = 0;
    samples::repair_checksums(scaled);
    auto rejected = read(scaled);
    REQUIRE_FALSE(rejected.ok());
    CHECK(rejected.error().code == fmt::ErrorCode::BadValue);
    CHECK(rejected.error().offset == envh_offset(scaled) + 60);
}

TEST_CASE("venv: invalid radiance scales", "[venv]") {
    Environment env = samples::sample_environment();
    for (const float bad : {0.0f, -0.0f, -2.0f, std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(), 1e35f}) {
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
