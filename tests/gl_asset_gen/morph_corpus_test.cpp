// Morph targets of the corpus: MorphStressTest compiles to an atlas of 8 named targets, and the
// stored deltas re-applied for several weight vectors give the positions and normals that
// morph_reference.h computes from the glTF: within 1e-3 of the bounding-box diagonal with
// RGBA16F, 1e-5 with RGBA32F (normals, unit vectors, within 1e-3 and 1e-5).
#include <catch2/catch.hpp>

#include <iostream>

#include "corpus.h"
#include "morph_check.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/geometry/geometry_encode.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;
namespace fs = std::filesystem;

namespace {

// `raw_geometry` false: at the options' level (the default codes the atlas, int16-meshopt).
vm::Mesh compile_to_file(const fs::path& in, const Options& options, const std::string& tag, bool raw_geometry = true) {
    const fs::path out = fs::path(VERVE_BINARY_DIR) / ("morph_corpus_" + tag + ".vmesh");
    // Float32 streams: the deltas are matched to the reference's vertices by position (see
    // morph_test.cpp); compact geometry's own error is checked in geometry_encode_test.cpp.
    Options o = options;
    if (raw_geometry) o.geometry.level = GeometryLevel::Raw;
    verve::diag::Reporter r;
    const auto result = run(in, out, o, std::nullopt, r);
    if (result.exit != verve::diag::ExitCode::Ok) r.print(std::cerr);
    REQUIRE(result.exit == verve::diag::ExitCode::Ok);
    for (const auto& d : r.diagnostics()) CHECK(d.code != "MorphTargetsIgnored");
    auto bytes = verve::fmt::read_file(out);
    REQUIRE(bytes);
    auto mesh = vm::read(*bytes);
    REQUIRE(mesh);
    return std::move(*mesh);
}

// Weight vectors for n targets: zero, each one alone, all at 1, all at 0.5, a spread in [0, 1] and
// one outside it (glTF allows any weight).
std::vector<std::vector<double>> weight_vectors(std::size_t n) {
    std::vector<std::vector<double>> w{std::vector<double>(n, 0.0), std::vector<double>(n, 1.0),
                                       std::vector<double>(n, 0.5)};
    for (std::size_t t = 0; t < n; ++t) {
        w.emplace_back(n, 0.0);
        w.back()[t] = 1;
    }
    std::vector<double> spread(n), wild(n);
    for (std::size_t t = 0; t < n; ++t) {
        spread[t] = static_cast<double>((t * 5 + 3) % 8) / 7.0;
        wild[t] = t % 2 == 0 ? -0.5 + 0.25 * static_cast<double>(t) : 1.5 - 0.3 * static_cast<double>(t);
    }
    w.push_back(spread);
    w.push_back(wild);
    return w;
}

// Compiles `rel` (a model with one mesh node) and compares every morphed submesh with the reference.
vm::Mesh check_model(const std::string& rel, vm::MorphEncoding encoding, double tolerance, std::size_t targets) {
    const fs::path path = test::corpus() / rel;
    Options o;
    o.morph_precision = encoding == vm::MorphEncoding::Rgba32f ? MorphPrecision::F32 : MorphPrecision::F16;
    vm::Mesh mesh =
        compile_to_file(path, o, fs::path(rel).stem().string() + "_" + std::string(vm::morph_encoding_name(encoding)));
    INFO(rel);
    REQUIRE(mesh.morph.encoding == encoding);
    REQUIRE(mesh.morph.targets.size() == targets);
    CHECK(mesh.morph.width <= 2048);

    const reference::Gltf g(path);
    const auto world = g.world_matrices();
    int node = -1;
    for (std::size_t n = 0; n < g.j["nodes"].size(); ++n)
        if (g.j["nodes"][n].contains("mesh")) node = static_cast<int>(n);
    REQUIRE(node >= 0);
    const auto& prims = g.j["meshes"][g.j["nodes"][node]["mesh"].get<int>()]["primitives"];
    std::vector<reference::MorphPrimitive> ref;
    for (const auto& p : prims) ref.emplace_back(g, p);
    std::vector<const reference::MorphPrimitive*> ptrs;
    for (const auto& r : ref) ptrs.push_back(&r);
    const double diag = morph_check::diagonal(ptrs, world[static_cast<std::size_t>(node)]);
    REQUIRE(mesh.nodes.size() == 1);
    REQUIRE(mesh.submeshes.size() == ref.size());
    double worst_p = 0, worst_n = 0;
    for (std::size_t s = 0; s < ref.size(); ++s) {
        const vm::Submesh& sub = mesh.submeshes[s];
        CHECK((sub.variant_bits & vm::kVariantMorph) != 0);
        CHECK(sub.morph_first_target == 0);  // the primitives share the mesh's targets
        CHECK(sub.morph_target_count == targets);
        const auto e = morph_check::compare(mesh, sub, ref[s], world[static_cast<std::size_t>(node)],
                                            weight_vectors(targets), diag);
        INFO("submesh " << s << ": " << e.vertices << " vertices");
        CHECK(e.unmatched == 0);
        worst_p = std::max(worst_p, e.position);
        worst_n = std::max(worst_n, e.normal);
    }
    WARN(rel << " " << vm::morph_encoding_name(encoding) << ": worst position error " << worst_p << " ("
             << worst_p / diag << " of the diagonal " << diag << "), worst normal error " << worst_n);
    CHECK(worst_p <= tolerance * diag);
    CHECK(worst_n <= tolerance);
    // The reported quantisation error stays within the same bound.
    for (const auto& t : mesh.morph.targets) CHECK(t.max_error <= tolerance * diag);
    return mesh;
}

const char* kStress = "models/morph/MorphStressTest/glTF/MorphStressTest.gltf";

}  // namespace

TEST_CASE("morph corpus: MorphStressTest, RGBA16F atlas, 8 named targets, within 1e-3 of the diagonal", "[morph]") {
    VERVE_REQUIRE_CORPUS("models/morph/MorphStressTest");
    const vm::Mesh mesh = check_model(kStress, vm::MorphEncoding::Rgba16f, 1e-3, 8);
    for (std::size_t t = 0; t < 8; ++t) {
        CHECK(mesh.morph.targets[t].name == "Key " + std::to_string(t + 1));
        CHECK(mesh.morph.targets[t].default_weight == 0.0f);
        CHECK(mesh.morph.targets[t].max_error > 0.0f);  // half precision rounds something
    }
}

TEST_CASE("morph corpus: MorphStressTest, RGBA32F atlas, within 1e-5 of the diagonal", "[morph]") {
    VERVE_REQUIRE_CORPUS("models/morph/MorphStressTest");
    const vm::Mesh mesh = check_model(kStress, vm::MorphEncoding::Rgba32f, 1e-5, 8);
    for (const auto& t : mesh.morph.targets) CHECK(t.max_error == 0.0f);
}

TEST_CASE("morph corpus: AnimatedMorphCube (rotated, scaled 100), MorphPrimitivesTest, Blender's cube", "[morph]") {
    VERVE_REQUIRE_CORPUS("models/morph");
    (void)check_model("models/morph/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", vm::MorphEncoding::Rgba16f, 1e-3,
                      2);
    const vm::Mesh prims = check_model("models/morph/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf",
                                       vm::MorphEncoding::Rgba16f, 1e-3, 1);
    CHECK(prims.morph.targets[0].default_weight == 0.5f);  // mesh.weights
    if (!test::corpus_present("models/blender/01_morphed_cube")) return;
    const vm::Mesh cube =
        check_model("models/blender/01_morphed_cube/01_morphed_cube.gltf", vm::MorphEncoding::Rgba32f, 1e-5, 2);
    CHECK(cube.morph.targets[0].name == "Bottom");
    CHECK(cube.morph.targets[1].name == "Top");
}

TEST_CASE("morph corpus: every morph model's coded atlas (the default) is within its budgets, against the exact deltas",
          "[morph]") {
    VERVE_REQUIRE_CORPUS("models/morph");
    for (const char* rel :
         {"models/khronos/AnimatedMorphSphere/glTF-Binary/AnimatedMorphSphere.glb", kStress,
          "models/morph/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",
          "models/morph/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf",
          "models/khronos/SimpleMorph/glTF/SimpleMorph.gltf", "models/blender/01_morphed_cube/01_morphed_cube.gltf"}) {
        if (!fs::exists(test::corpus() / rel)) continue;
        INFO(rel);
        Options exact;
        exact.morph_precision = MorphPrecision::F32;
        const std::string tag = fs::path(rel).stem().string();
        const vm::Mesh a = compile_to_file(test::corpus() / rel, exact, tag + "_exact");
        const vm::Mesh b = compile_to_file(test::corpus() / rel, Options{}, tag + "_coded", false);
        const double diag = scene_diagonal(a);
        const auto e = morph_check::coded_errors(a, b);
        WARN(rel << ": coded morph deltas within " << e.position / diag << " of the diagonal, " << e.normal_degrees
                 << " deg normals, " << e.tangent_degrees << " deg tangents");
        CHECK(e.position <= 1e-4 * diag);
        CHECK(e.normal_degrees <= 1.0);
        CHECK(e.tangent_degrees <= 2.0);
        for (std::size_t r = 0; r < e.record_position.size(); ++r)
            CHECK(b.morph.targets[r].max_error == Approx(e.record_position[r]).epsilon(1e-6).margin(1e-12));
    }
}
