// common/'s math: vec3.h against the expressions it replaced, sequence.h against a bit-by-bit
// reference of the radical inverse.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>

#include "verve/math/sequence.h"
#include "verve/math/vec3.h"

using namespace verve;

TEST_CASE("vec3: dot, cross, length, normalize on the struct and on std::array", "[common][math]") {
    using V = math::Vec3<double>;
    const V a{1, 2, 3}, b{-4, 5, 0.5};
    CHECK(math::dot(a, b) == 1 * -4 + 2 * 5 + 3 * 0.5);
    const V c = math::cross(a, b);
    CHECK(math::dot(c, a) == Approx(0).margin(1e-12));  // orthogonal to both
    CHECK(math::dot(c, b) == Approx(0).margin(1e-12));
    CHECK(math::length(V{3, 4, 12}) == 13);
    // Scalar on either side, an integer scalar converted: the same bits.
    const V s1 = 2 * a, s2 = a * 2.0;
    CHECK((s1.x == s2.x && s1.y == s2.y && s1.z == s2.z));
    const V n = math::normalize(b);
    CHECK(math::length(n) == Approx(1).epsilon(1e-15));
    // Multiplying by the reciprocal, as mikktspace.c and the shaders do (not a division).
    const double inv = 1.0 / std::sqrt(16.0 + 25.0 + 0.25);
    CHECK(n.x == inv * -4.0);
    const V zero = math::normalize(V{});
    CHECK((zero.x == 0 && zero.y == 0 && zero.z == 0));  // stays zero, never NaN
    const math::Vec3<float> f = math::normalize(math::Vec3<float>{0, 0, 2});
    CHECK(f.z == 1.0f);

    const std::array<double, 3> p{1, 2, 3}, q{-4, 5, 0.5};
    CHECK(math::dot(p, q) == math::dot(a, b));
    const auto r = math::cross(p, q);
    CHECK((r[0] == c.x && r[1] == c.y && r[2] == c.z));
    CHECK(math::length(std::array<double, 3>{3, 4, 12}) == 13);
}

TEST_CASE("sequence: the radical inverse mirrors the bits of i behind the binary point", "[common][math]") {
    CHECK(math::radical_inverse_2(0) == 0.0);
    CHECK(math::radical_inverse_2(1) == 0.5);
    CHECK(math::radical_inverse_2(2) == 0.25);
    CHECK(math::radical_inverse_2(3) == 0.75);
    CHECK(math::radical_inverse_2(0xFFFFFFFFu) == 1.0 - std::ldexp(1.0, -32));
    for (std::uint32_t i = 0; i < 5000; i += 7) {
        double reference = 0, weight = 0.5;  // sum of bit k of i times 2^-(k+1)
        for (int k = 0; k < 32; ++k, weight *= 0.5)
            if ((i >> k) & 1u) reference += weight;
        REQUIRE(math::radical_inverse_2(i) == reference);
    }
    static_assert(math::radical_inverse_2(1) == 0.5, "usable in constant expressions");
}
