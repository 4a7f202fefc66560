// The compact geometry stage through the whole pipeline: default (compressed) output read back
// within the reported errors, morph deltas much larger than the mesh, the raw level's 1.0
// layout, and the same bytes whatever the thread count.
#include <catch2/catch.hpp>

#include <tbb/task_arena.h>

#include <cmath>

#include "test_gltf.h"
#include "verve/formats/half.h"
#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;

namespace {

constexpr float kDelta = 1234.567f;  // the morph target lifts one corner 1234 units: 1000x the mesh

// test_gltf.h's 1 x 1 quad (z = 0, normals +Z, UVs) with one morph target moving vertex 2 by
// kDelta along z (its deltas in a second buffer).
nlohmann::json morphed_quad() {
    nlohmann::json j = test::quad_document();
    test::Bin bin;
    bin.append(std::vector<float>{0, 0, 0, 0, 0, 0, 0, 0, kDelta, 0, 0, 0});
    j["buffers"].push_back({{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}});
    const std::size_t view = j["bufferViews"].size(), accessor = j["accessors"].size();
    j["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 48}});
    j["accessors"].push_back({{"bufferView", view},
                              {"componentType", 5126},
                              {"count", 4},
                              {"type", "VEC3"},
                              {"min", {0, 0, 0}},
                              {"max", {0, 0, kDelta}}});
    j["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", accessor}}};
    j["meshes"][0]["weights"] = {0.5};
    return j;
}

Compiled compile_json(const nlohmann::json& j, const Options& o) {
    verve::diag::Reporter reporter;
    auto doc = test::load_json(j, reporter);
    REQUIRE(doc);
    auto out = compile(*doc, o, reporter);
    INFO((reporter.diagnostics().empty() ? std::string() : reporter.diagnostics()[0].message));
    REQUIRE(out);
    return std::move(*out);
}

}  // namespace

TEST_CASE("geometry stage: morph deltas 1000x the mesh, positions within 1e-4 of the diagonal", "[geometry]") {
    const Compiled c = compile_json(morphed_quad(), Options{});
    const GeometryStats& g = c.stats.geometry;
    CHECK(g.level == "compressed");
    // The diagonal holds the morphed shape (node boxes cover every weight in [0, 1]).
    CHECK(g.scene_diagonal >= kDelta);
    const StreamSummary& p = g.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
    INFO("position error " << p.max_error << " (" << p.max_error_relative << " of the diagonal), bits " << p.min_bits);
    CHECK(p.max_error_relative <= 1e-4);
    // The morph delta is coded (int16-meshopt): its error, recomputed here from the stored code
    // and step, within 1e-4 of the diagonal (RGBA16F's would be 0.433, 3.5e-4 of it), and reported
    // per target.
    REQUIRE(c.mesh.morph.encoding == vm::MorphEncoding::Int16Meshopt);
    const vm::Submesh& s = c.mesh.submeshes[0];
    double coded_error = 0;
    for (std::size_t v = 0; v < s.vertex_count; ++v) {
        const std::size_t i = s.morph_base_texel + v * s.morph_texels_per_vertex;
        const float z = static_cast<float>(c.mesh.morph.codes[i * 3 + 2]) * c.mesh.morph.steps[0][0];
        if (z != 0) coded_error = std::abs(double(z) - double(kDelta));
    }
    const double half_error =
        std::abs(double(verve::fmt::half_to_float(verve::fmt::float_to_half(kDelta))) - double(kDelta));
    INFO("morph delta error " << c.stats.morph.max_position_error << " = " << coded_error / g.scene_diagonal
                              << " of the diagonal (RGBA16F: " << half_error / g.scene_diagonal << ")");
    CHECK(coded_error <= 1e-4 * g.scene_diagonal);
    CHECK(c.stats.morph.max_position_error == Approx(coded_error));
    CHECK(c.mesh.morph.targets[0].max_error == Approx(coded_error));

    // Written and read back: the decoded positions lie within the reported error of the source.
    auto bytes = vm::write(c.mesh);
    REQUIRE(bytes.ok());
    auto back = vm::read(*bytes);
    REQUIRE(back.ok());
    const auto& src = c.mesh.submeshes[0].attributes[0];
    const auto& dec = back->submeshes[0].attributes[0];
    REQUIRE(src.size() == dec.size());
    for (std::size_t v = 0; v < src.size() / 3; ++v) {
        double d2 = 0;
        for (std::size_t k = 0; k < 3; ++k)
            d2 += (double(dec[v * 3 + k]) - src[v * 3 + k]) * (double(dec[v * 3 + k]) - src[v * 3 + k]);
        CHECK(std::sqrt(d2) <= p.max_error + 1e-6);
    }
    CHECK(back->submeshes[0].geometry.meshopt);
    CHECK(back->morph.texels == c.mesh.morph.texels);
}

TEST_CASE("geometry stage: raw writes the 1.0 layout, quantized and compressed the same GPU bytes", "[geometry]") {
    Options o;
    o.geometry.level = GeometryLevel::Raw;
    const Compiled raw = compile_json(morphed_quad(), o);
    CHECK(raw.mesh.submeshes[0].geometry.is_plain());
    o.geometry.level = GeometryLevel::Quantized;
    const Compiled quantized = compile_json(morphed_quad(), o);
    const Compiled compressed = compile_json(morphed_quad(), Options{});
    CHECK_FALSE(quantized.mesh.submeshes[0].geometry.meshopt);
    CHECK(quantized.mesh.submeshes[0].geometry.packed == compressed.mesh.submeshes[0].geometry.packed);
    CHECK(raw.stats.geometry.gpu_vertex_bytes == raw.stats.geometry.float_vertex_bytes);
    CHECK(compressed.stats.geometry.gpu_vertex_bytes < raw.stats.geometry.gpu_vertex_bytes);
}

TEST_CASE("geometry stage: the same bytes on 1 and 2 threads", "[geometry]") {
    std::vector<std::uint8_t> one, two;
    tbb::task_arena(1).execute([&] { one = *vm::write(compile_json(morphed_quad(), Options{}).mesh); });
    tbb::task_arena(2).execute([&] { two = *vm::write(compile_json(morphed_quad(), Options{}).mesh); });
    CHECK(one == two);
}
