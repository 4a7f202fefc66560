// ltc.bin: round trip, half storage and invariants.
#include <catch2/catch.hpp>

#include "round_trip.h"
#include "samples.h"

using namespace verve;
using namespace verve::ltc;

TEST_CASE("ltc: write -> read -> write is byte-identical in both encodings", "[ltc]") {
    for (Encoding e : {Encoding::Float32, Encoding::Float16}) {
        const Tables t = samples::sample_ltc(e);
        const Tables back = samples::rewrite_identical(t, &ltc::read);
        CHECK(back.size == 4);
        CHECK(back.stats.size() == 16);
        if (e == Encoding::Float32) CHECK(back.ltc1 == t.ltc1);
        if (e == Encoding::Float16) CHECK(back.ltc1[5][0] == Approx(t.ltc1[5][0]).epsilon(1e-3));
    }
}

TEST_CASE("ltc: texel (a, t) lives at index a + N * t", "[ltc]") {
    const Tables t = samples::sample_ltc();
    // sample_ltc sets m00 = 0.1 + a and m20 = 0.01 t.
    CHECK(t.ltc1[2 + 4 * 3][0] == Approx(2.1f));
    CHECK(t.ltc1[2 + 4 * 3][1] == Approx(0.03f));
}

TEST_CASE("ltc: invariants", "[ltc]") {
    Tables t = samples::sample_ltc();
    SECTION("positive determinant") {
        t.ltc1[3] = {1, 2, 2, 1};
        CHECK(write(t).error().code == fmt::ErrorCode::BadValue);
    }
    SECTION("finite values") {
        t.ltc2[7][0] = std::numeric_limits<float>::quiet_NaN();
        CHECK(write(t).error().code == fmt::ErrorCode::BadValue);
    }
    SECTION("half overflow is refused, not stored as Inf") {
        t.encoding = Encoding::Float16;
        t.ltc1[0] = {1e6f, 0, 0, 1};
        CHECK_FALSE(write(t).ok());
    }
    SECTION("table size") {
        t.size = 1;
        CHECK_FALSE(write(t).ok());
    }
    SECTION("statistics are optional") {
        t.stats.clear();
        auto bytes = write(t);
        REQUIRE(bytes.ok());
        auto back = read(*bytes);
        REQUIRE(back.ok());
        CHECK(back->stats.empty());
    }
}
