// .venv: round trip and invariants.
#include <catch2/catch.hpp>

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
