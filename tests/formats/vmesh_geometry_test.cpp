// Compact geometry (vmesh 1.1): quantization error bounds against brute-force references, the
// stiff cases of issue 14, write/read round trips, 1.0 compatibility and corrupt coded streams.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "repair_checksums.h"
#include "samples.h"
#include "verve/formats/vmesh_geometry.h"

using namespace verve;
using namespace verve::vmesh;

namespace {

constexpr auto kP = static_cast<std::size_t>(Attribute::Position);
constexpr auto kN = static_cast<std::size_t>(Attribute::Normal);
constexpr auto kUv0 = static_cast<std::size_t>(Attribute::Uv0);

std::array<float, 3> random_unit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    std::array<float, 3> v{g(rng), g(rng), g(rng)};
    const float l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (float& x : v) x /= l;
    return v;
}

// A one-triangle-strip grid of n x n vertices: positions p(i, j), unit normals, uvs uv(i, j).
Submesh grid(int n, const std::function<std::array<float, 3>(float, float)>& p,
             const std::function<std::array<float, 2>(float, float)>& uv) {
    Submesh s;
    s.vertex_count = static_cast<std::uint32_t>(n * n);
    std::mt19937 rng(3);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            for (float x : p(float(i), float(j))) s.attributes[kP].push_back(x);
            for (float x : random_unit(rng)) s.attributes[kN].push_back(x);
            for (float x : uv(float(i), float(j))) s.attributes[kUv0].push_back(x);
        }
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const auto a = static_cast<std::uint32_t>(j * n + i);
            const auto w = static_cast<std::uint32_t>(n);
            s.indices.insert(s.indices.end(), {a, a + 1, a + w + 1, a, a + w + 1, a + w});
        }
    return s;
}

// The largest Euclidean distance between the dequantised positions and the source, in double.
double position_error(const Submesh& quantized, const std::vector<float>& source) {
    Submesh back = quantized;
    dequantize_geometry(back);
    double worst = 0;
    for (std::size_t v = 0; v < source.size() / 3; ++v) {
        double d2 = 0;
        const GeometryEncoding& g = quantized.geometry;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t q = g.packed[kP][v * 8 + 2 * k] | (g.packed[kP][v * 8 + 2 * k + 1] << 8);
            const double x = double(g.position_offset[k]) + double(g.position_scale) * (q / 65535.0);
            d2 += (x - source[v * 3 + k]) * (x - source[v * 3 + k]);
        }
        worst = std::max(worst, std::sqrt(d2));
    }
    return worst;
}

double diagonal_of(const std::vector<float>& p) {
    std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = 0; i < p.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], double(p[i]));
        hi[i % 3] = std::max(hi[i % 3], double(p[i]));
    }
    return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

}  // namespace

TEST_CASE("geometry: octahedral 8 and 16 bits stay within their bounds, checked by a brute-force search",
          "[geometry]") {
    std::mt19937 rng(11);
    double worst8 = 0, worst16 = 0;
    for (int i = 0; i < 4000; ++i) {
        const auto n = random_unit(rng);
        const auto q8 = oct_encode(n, 127);
        worst8 = std::max(worst8, angle_degrees(oct_decode(q8[0], q8[1], 127), n));
        const auto q16 = oct_encode(n, 32767);
        worst16 = std::max(worst16, angle_degrees(oct_decode(q16[0], q16[1], 32767), n));
    }
    INFO("largest error: 8 bits " << worst8 << " deg, 16 bits " << worst16 << " deg");
    CHECK(worst8 < 1.0);  // the normal budget of issue 14
    CHECK(worst16 < 0.01);
    // The encoder keeps the nearest code when it is within 100 / 127 degrees, else the best of
    // its four neighbours: never worse than that threshold or the best of the whole 8-bit grid.
    for (int i = 0; i < 10; ++i) {
        const auto n = random_unit(rng);
        const auto q = oct_encode(n, 127);
        const double ours = angle_degrees(oct_decode(q[0], q[1], 127), n);
        double best = 180;
        for (int x = -127; x <= 127; ++x)
            for (int y = -127; y <= 127; ++y) best = std::min(best, angle_degrees(oct_decode(x, y, 127), n));
        CHECK(ours <= std::max(100.0 / 127.0, best + 0.05));
    }
}

TEST_CASE("geometry: stiff cases keep positions within 1e-4 of the diagonal and uvs within a quarter texel",
          "[geometry]") {
    struct Case {
        const char* name;
        std::function<std::array<float, 3>(float, float)> p;
    };
    const Case cases[] = {
        {"flat (zero extent in z)",
         [](float i, float j) {
             return std::array<float, 3>{i * 0.1f, j * 0.1f, 0.0f};
         }},
        {"1e6 units from the origin",
         [](float i, float j) {
             return std::array<float, 3>{1e6f + i * 0.5f, -1e6f + j * 0.5f, 1e6f + (i * j) * 0.01f};
         }},
        {"a 1e-6-unit model",
         [](float i, float j) {
             return std::array<float, 3>{i * 1e-7f, j * 1e-7f, (i + j) * 3e-8f};
         }},
        {"a single point (zero extent)",
         [](float, float) {
             return std::array<float, 3>{2.5f, -1.0f, 7.0f};
         }},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        Submesh s = grid(12, c.p, [](float i, float j) { return std::array<float, 2>{i / 11.0f, j / 11.0f}; });
        const std::vector<float> source = s.attributes[kP];
        QuantizeContext context;
        context.scene_diagonal = diagonal_of(source);
        context.uv_texels = {4096, 0};
        const GeometryErrors e = quantize_geometry(s, {}, context);
        const double worst = position_error(s, source);
        // Printed: the issue asks for each stiff case's error.
        WARN(c.name << ": position error " << e[kP].max_error << " (recomputed " << worst << ", "
                    << e[kP].max_error / context.scene_diagonal << " of the diagonal " << context.scene_diagonal
                    << ") with " << e[kP].bits << " bits; uv " << e[kUv0].max_error * 4096 << " texels; normals "
                    << e[kN].max_error << " deg");
        CHECK(e[kP].format == StreamFormat::Unorm16);
        CHECK(worst == Approx(e[kP].max_error).margin(1e-12 * (1 + context.scene_diagonal)));
        CHECK(worst <= 1e-4 * context.scene_diagonal + 1e-30);
        CHECK(e[kUv0].max_error * 4096 <= 0.25);
        CHECK(e[kN].max_error < 1.0);
    }
}

TEST_CASE("geometry: uvs tiling far outside [0, 1] keep a quarter texel, float32 where 16 bits cannot", "[geometry]") {
    const auto flat = [](float i, float j) { return std::array<float, 3>{i, j, 0}; };
    // 8 tiles of a 1024 texture: 8192 texels of range, within 16 bits.
    Submesh tiled = grid(6, flat, [](float i, float j) {
        return std::array<float, 2>{-4.0f + i * 1.6f, 3.0f + j * 1.6f};
    });
    const GeometryErrors e = quantize_geometry(tiled, {}, {10, {1024, 0}});
    WARN("uvs over 8 tiles of 1024 texels: " << e[kUv0].bits << " bits, error " << e[kUv0].max_error * 1024
                                             << " texels");
    CHECK(e[kUv0].format == StreamFormat::Unorm16);
    CHECK(e[kUv0].max_error * 1024 <= 0.25);
    // 1000 tiles of a 4096 texture: no 16-bit grid holds a quarter texel, the stream stays float.
    Submesh far = grid(6, flat, [](float i, float j) { return std::array<float, 2>{i * 200.0f, -j * 200.0f}; });
    const GeometryErrors f = quantize_geometry(far, {}, {10, {4096, 0}});
    CHECK(f[kUv0].format == StreamFormat::Float32);
    CHECK(far.geometry.formats[kUv0] == StreamFormat::Float32);
}

TEST_CASE("geometry: compact files round-trip, decode within the errors and rewrite byte-identically", "[geometry]") {
    for (const bool meshopt : {false, true}) {
        INFO((meshopt ? "meshopt" : "quantized"));
        const Mesh source = samples::sample_mesh();
        const Mesh compact = samples::compact_sample_mesh(meshopt);
        auto bytes = write(compact);
        REQUIRE(bytes.ok());
        auto back = read(*bytes);
        INFO((back.ok() ? "" : back.error().message));
        REQUIRE(back.ok());
        CHECK(back->minor_version == 1);
        for (std::size_t i = 0; i < source.submeshes.size(); ++i) {
            const Submesh& a = source.submeshes[i];
            const Submesh& b = back->submeshes[i];
            CHECK(b.indices == a.indices);
            CHECK(b.geometry.packed == compact.submeshes[i].geometry.packed);
            CHECK(b.geometry.meshopt == meshopt);
            for (std::size_t k = 0; k < a.attributes[kP].size(); ++k)
                CHECK(std::abs(b.attributes[kP][k] - a.attributes[kP][k]) <= 4.0 / 65535 * 4);
            for (std::size_t k = 0; k < a.attributes[kN].size(); ++k)
                CHECK(std::abs(b.attributes[kN][k] - a.attributes[kN][k]) < 0.02);
        }
        auto again = write(*back);
        REQUIRE(again.ok());
        CHECK(*again == *bytes);
    }
}

TEST_CASE("geometry: 1.0 files are read, a 1.0 file with compact geometry is not", "[geometry]") {
    auto plain = *write(samples::sample_mesh());
    plain[6] = 0;  // minor 0
    samples::repair_checksums(plain);
    auto old = read(plain);
    INFO((old.ok() ? "" : old.error().message));
    REQUIRE(old.ok());
    CHECK(old->minor_version == 0);
    auto compact = *write(samples::compact_sample_mesh(true));
    compact[6] = 0;
    samples::repair_checksums(compact);
    auto rejected = read(compact);
    REQUIRE_FALSE(rejected.ok());
    CHECK(rejected.error().message.find("VENC") != std::string::npos);
}

TEST_CASE("geometry: truncated and corrupt meshopt streams give a diagnostic naming the chunk and offset",
          "[geometry]") {
    const Mesh compact = samples::compact_sample_mesh(true);
    const auto file = *write(compact);
    auto parsed = fmt::parse_container(file, kMagic, kVersion.major);
    REQUIRE(parsed.ok());
    const fmt::ChunkView* vtxd = parsed->find(fmt::fourcc("VTXD"));
    const fmt::ChunkView* venc = parsed->find(fmt::fourcc("VENC"));
    REQUIRE(vtxd);
    REQUIRE(venc);
    // Shorten the first coded stream by one byte in its VENC record: the layout moves and the
    // decoder sees a truncated stream.
    auto shorter = file;
    std::uint32_t size = 0;
    std::memcpy(&size, &shorter[venc->offset + 24], 4);
    --size;
    std::memcpy(&shorter[venc->offset + 24], &size, 4);
    samples::repair_checksums(shorter);
    auto r = read(shorter);
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK((r.error().code == fmt::ErrorCode::BadValue || r.error().code == fmt::ErrorCode::BadLayout));
    // Bit flips inside VTXD: never a crash; a rejection names VTXD (or the layout) with an offset in the
    // file.
    std::mt19937 rng(5);
    std::uniform_int_distribution<std::size_t> where(0, vtxd->payload.size() - 1);
    int rejected = 0;
    for (int i = 0; i < 300; ++i) {
        auto bytes = file;
        const std::size_t at = vtxd->offset + where(rng);
        bytes[at] ^= static_cast<std::uint8_t>(1u << (i % 8));
        samples::repair_checksums(bytes);
        auto m = read(bytes);
        if (m.ok()) continue;
        ++rejected;
        INFO(m.error().message);
        CHECK(m.error().offset < file.size());
        const bool located = m.error().message.find("VTXD") != std::string::npos ||
                             m.error().code == fmt::ErrorCode::BadLayout ||
                             m.error().code == fmt::ErrorCode::BadReference;
        CHECK(located);
    }
    CHECK(rejected > 0);
}
