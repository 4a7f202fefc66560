// The coded morph atlas (vmesh 1.2, MRPH encoding 3 int16-meshopt; vmesh_morph.h): its error
// against the float deltas by brute force, the round trip, and damaged MRPD bytes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "repair_checksums.h"
#include "samples.h"
#include "verve/formats/vmesh_geometry.h"
#include "verve/formats/vmesh_morph.h"

using namespace verve;
using namespace verve::vmesh;

namespace {

// The payload range of chunk `type` in a valid file.
std::pair<std::size_t, std::size_t> chunk_range(const std::vector<std::uint8_t>& bytes, const char (&type)[5]) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    REQUIRE(parsed);
    const fmt::ChunkView* c = parsed->find(fmt::fourcc(type));
    REQUIRE(c);
    return {c->offset, c->offset + c->payload.size()};
}

}  // namespace

TEST_CASE("coded morph: every decoded delta within the budget of its float value (brute force), exact products",
          "[vmesh][morph]") {
    Mesh exact = samples::compact_sample_mesh(true);
    samples::to_float_morph_atlas(exact);
    Mesh coded = exact;
    const double budget = 1e-3;
    const auto errors = quantize_morph_atlas(coded, {budget, 1, 2, {}});
    REQUIRE(errors);
    REQUIRE(coded.morph.encoding == MorphEncoding::Int16Meshopt);
    REQUIRE(coded.morph.steps.size() == coded.morph.targets.size());
    for (const Submesh& s : coded.submeshes)
        for (std::size_t t = 0; t < s.morph_target_count; ++t) {
            double worst = 0;
            for (std::size_t v = 0; v < s.vertex_count; ++v) {
                const auto a = morph_delta(exact.morph, s, t, v, 0), b = morph_delta(coded.morph, s, t, v, 0);
                double e2 = 0;
                for (std::size_t c = 0; c < 3; ++c) {
                    e2 += (double{a[c]} - b[c]) * (double{a[c]} - b[c]);
                    // Never overshoots (toward zero), and is exactly float32(code) * step.
                    CHECK(std::abs(b[c]) <= std::abs(a[c]));
                    CHECK((a[c] >= 0) == (b[c] >= 0 || b[c] == 0));
                    const std::size_t i = s.morph_base_texel + (t * s.vertex_count + v) * s.morph_texels_per_vertex;
                    CHECK(b[c] == static_cast<float>(coded.morph.codes[i * 3 + c]) *
                                      coded.morph.steps[s.morph_first_target + t][0]);
                }
                worst = std::max(worst, std::sqrt(e2));
                // The normal deltas (no base normal here: the angle between the deltas themselves).
                const auto n0 = morph_delta(exact.morph, s, t, v, 1), n1 = morph_delta(coded.morph, s, t, v, 1);
                CHECK(angle_degrees(n0, n1) <= 1.0);
            }
            CHECK(worst <= budget);
            CHECK(coded.morph.targets[s.morph_first_target + t].max_error == static_cast<float>(worst));
            CHECK((*errors)[s.morph_first_target + t].position == worst);
        }
    // The padding texels are zero.
    const std::uint64_t used = packed_morph_texels(coded.submeshes);
    for (std::size_t k = used * 16; k < coded.morph.texels.size(); ++k) CHECK(coded.morph.texels[k] == 0);
}

TEST_CASE("coded morph: write -> read -> write is byte-identical, the model is decoded", "[vmesh][morph]") {
    const Mesh m = samples::coded_morph_sample_mesh();
    auto bytes = write(m);
    REQUIRE(bytes);
    auto back = read(*bytes);
    REQUIRE(back);
    CHECK(back->morph.encoding == MorphEncoding::Int16Meshopt);
    CHECK(back->morph.steps == m.morph.steps);
    CHECK(back->morph.codes == m.morph.codes);
    CHECK(back->morph.texels == m.morph.texels);
    auto again = write(*back);
    REQUIRE(again);
    CHECK(*again == *bytes);
    // MRPD: 12 bytes of steps per target, the size of the one morphed submesh's block, the block
    // (a 16-texel atlas codes to more than its 128 raw RGBA16F bytes: meshopt's fixed costs).
    const auto [begin, end] = chunk_range(*bytes, "MRPD");
    std::uint32_t block = 0;
    std::memcpy(&block, &(*bytes)[begin + 24], 4);
    CHECK(end - begin == 24 + 4 + block);
}

TEST_CASE("coded morph: damaged MRPD bytes fail with their chunk and offset, or decode canonically", "[vmesh][morph]") {
    const auto good = *write(samples::coded_morph_sample_mesh());
    const auto [begin, end] = chunk_range(good, "MRPD");
    std::size_t rejected = 0;
    for (std::size_t at = begin; at < end; ++at)
        for (int bit = 0; bit < 8; ++bit) {
            auto bytes = good;
            bytes[at] = static_cast<std::uint8_t>(bytes[at] ^ (1u << bit));
            samples::repair_checksums(bytes);
            auto r = read(bytes);
            INFO("byte " << at << " bit " << bit);
            if (r) {  // another valid coding (or step) of some data: rewritten canonically
                auto w = write(*r);
                REQUIRE(w);
                auto rr = read(*w);
                REQUIRE(rr);
                CHECK(*write(*rr) == *w);
                continue;
            }
            ++rejected;
            CHECK(r.error().offset >= begin);
            CHECK(r.error().offset <= end);
            CHECK(r.error().message.find("MRPD") != std::string::npos);
        }
    CHECK(rejected > 0);
    // A block size one byte off, a NaN step.
    auto sized = good;
    sized[begin + 12 * 2] ^= 1;  // the first block's size (after 2 targets' steps)
    samples::repair_checksums(sized);
    auto r1 = read(sized);
    REQUIRE_FALSE(r1);
    CHECK(r1.error().code == fmt::ErrorCode::BadLayout);
    auto nan = good;
    const std::uint32_t q = 0x7fc00000;
    std::memcpy(&nan[begin], &q, 4);
    samples::repair_checksums(nan);
    auto r2 = read(nan);
    REQUIRE_FALSE(r2);
    CHECK(r2.error().code == fmt::ErrorCode::BadValue);
    CHECK(r2.error().offset == begin);
}

TEST_CASE("coded morph: written as 1.2, and a 1.0 or 1.1 file with the int16-meshopt encoding is rejected",
          "[vmesh][morph]") {
    Mesh m = samples::sample_mesh();  // plain geometry: no VENC, nothing shared
    samples::to_float_morph_atlas(m);
    const auto floats = *write(m);
    CHECK(floats[6] == kMinorBase);  // the float atlas needs no more than 1.1
    REQUIRE(quantize_morph_atlas(m, {1e-3, 1, 2, {}}));
    const auto bytes = *write(m);
    CHECK(bytes[6] == kMinorCodedMorph);  // the lowest minor every reader of the encoding accepts
    REQUIRE(read(bytes));
    for (int minor : {0, 1}) {
        INFO("minor " << minor);
        auto older = bytes;
        older[6] = static_cast<std::uint8_t>(minor);
        samples::repair_checksums(older);
        auto r = read(older);
        REQUIRE_FALSE(r);
        CHECK(r.error().code == fmt::ErrorCode::BadValue);
        CHECK(r.error().offset == chunk_range(older, "MRPH").first + 8);
        CHECK_THAT(r.error().message, Catch::Contains("int16-meshopt") && Catch::Contains("needs 1.2"));
    }
    // A model that says it is 1.1 cannot hold the encoding either (write() validates it).
    m.minor_version = kMinorBase;
    CHECK_FALSE(write(m));
}

TEST_CASE("coded morph: deltas the budget cannot code in 16 bits are left to the float atlas", "[vmesh][morph]") {
    Mesh m = samples::compact_sample_mesh(true);
    samples::to_float_morph_atlas(m);
    const Mesh before = m;
    // Deltas up to 0.25 with steps of 1e-9 / sqrt(3): codes far beyond 32767.
    CHECK_FALSE(quantize_morph_atlas(m, {1e-9, 1, 2, {}}));
    CHECK(m.morph.encoding == MorphEncoding::Rgba32f);
    CHECK(m.morph.texels == before.morph.texels);
    CHECK(m.morph.codes.empty());
    // A broken packing (the model validate() checks) is refused on write.
    Mesh coded = samples::coded_morph_sample_mesh();
    coded.morph.codes[0] = -32768;
    CHECK_FALSE(write(coded));
}
