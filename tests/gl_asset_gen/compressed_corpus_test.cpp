// The corpus's compressed samples against an independent decode: glTF-Transform's CLI (npm
// @gltf-transform/cli, pinned in scripts/test; its Draco and meshopt decoders are draco3dgltf's
// and meshoptimizer's JavaScript builds) rewrites each file with plain accessors
// (`gltf-transform dequantize IN OUT.glb`), gl_asset_gen compiles both, and the geometry must be
// the same set of triangles within the quantisation the file declares. Also a corpus model we
// compress with glTF-Transform (`meshopt`, `draco`: quantised attributes and filters), decoded by
// both sides. Skips with a message when the corpus, node or the CLI is absent.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "compressed_compare.h"
#include "corpus.h"
#include "process.h"
#include "scratch_dir.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
using namespace verve::gl_asset_gen::test;
namespace fs = std::filesystem;

namespace {

// The CLI that scripts/test installs (build/npm), or one named by $GLTF_TRANSFORM.
std::string gltf_transform() {
    if (const char* env = std::getenv("GLTF_TRANSFORM")) return env;
    if (verve::test_support::shell("node --version") != 0) return "";
    for (const fs::path& p : {fs::path(VERVE_SOURCE_DIR) / "build/npm", fs::path(VERVE_BINARY_DIR) / "npm",
                              fs::path(VERVE_BINARY_DIR) / "../npm"}) {
        const fs::path exe = p / "node_modules/.bin/gltf-transform";
        if (fs::exists(exe)) return exe.string();
    }
    return "";
}

#define REQUIRE_GLTF_TRANSFORM(exe)                                                                     \
    const std::string exe = gltf_transform();                                                           \
    if (exe.empty()) {                                                                                  \
        WARN(                                                                                           \
            "SKIPPED: node or @gltf-transform/cli is absent (scripts/test installs it into build/npm; " \
            "or set GLTF_TRANSFORM)");                                                                  \
        return;                                                                                         \
    }

fs::path work_dir() {
    return verve::test_support::scratch_dir("gl_asset_gen_compressed");
}

void run_cli(const std::string& exe, const std::string& args) {
    std::string log;
    const int rc = verve::test_support::shell(verve::test_support::command(exe, args), &log);
    INFO(args << ":\n" << log);
    REQUIRE(rc == 0);
}

verve::vmesh::Mesh compile_file(const fs::path& path) {
    verve::diag::Reporter r;
    LoadFailure failure;
    auto doc = load(path, r, failure);
    INFO(all_diagnostics(r));
    REQUIRE(doc);
    return compile_unoptimized(*doc, r);
}

// Ours on `compressed` against ours on glTF-Transform's plain rewrite of it (which our decoders
// never touch). `pos_step` is the declared position quantisation relative to the bounding-box
// diagonal (0 for float positions), `nrm_tol` the normals' (one step of their encoding).
void compare_with_oracle(const std::string& exe, const fs::path& compressed, double pos_step, double nrm_tol) {
    const fs::path plain = work_dir() / (compressed.filename().string() + ".dequantized.glb");
    run_cli(exe, "dequantize \"" + compressed.string() + "\" \"" + plain.string() + "\"");
    const auto ours = triangles_of(compile_file(compressed));
    const auto theirs = triangles_of(compile_file(plain));
    INFO(compressed.filename().string() << ": " << ours.size() << " triangles, reference " << theirs.size());
    REQUIRE(ours.size() == theirs.size());
    REQUIRE(!ours.empty());
    const double diag = diagonal(theirs);
    const double tol = diag * std::max(pos_step, 1e-6);
    const Match m = match_triangles(ours, theirs, tol, nrm_tol);
    INFO("max position error " << m.max_position_error << " (tolerance " << tol << "), max normal error "
                               << m.max_normal_error);
    CHECK(m.unmatched == 0);
}

}  // namespace

TEST_CASE("compressed corpus samples compile to glTF-Transform's decode of them", "[decompress][corpus]") {
    VERVE_REQUIRE_CORPUS("models/compressed");
    REQUIRE_GLTF_TRANSFORM(exe);
    const fs::path dir = corpus() / "models/compressed";
    // BoxDraco: Draco's default 11-bit positions over a unit box, 8-bit normals; BoxMeshopt: 16-bit
    // normalised positions, 8-bit octahedral normals. The decoders are exact on the integers, so
    // one step is a generous bound.
    compare_with_oracle(exe, dir / "BoxDraco.gltf", 1.0 / 2047, 1.0 / 127);
    compare_with_oracle(exe, dir / "BoxMeshopt.gltf", 1.0 / 32767, 1.0 / 127);
    compare_with_oracle(exe, dir / "BoxMeshopt.glb", 1.0 / 32767, 1.0 / 127);
}

TEST_CASE("a corpus model compressed by glTF-Transform (meshopt with filters, Draco) decodes to the original",
          "[decompress][corpus]") {
    // glTF-Transform's dequantized rewrite of these fails our validate() (8-bit normals are not
    // unit length within glTF-Validator's tolerance), so they are compared with the plain
    // original instead: quantisation only, 14-bit positions and 8 (meshopt) or 10 (Draco) bit normals.
    const fs::path model = "models/khronos/WaterBottle/glTF/WaterBottle.gltf";
    VERVE_REQUIRE_CORPUS(model);
    REQUIRE_GLTF_TRANSFORM(exe);
    const auto original = triangles_of(compile_file(corpus() / model));
    const double diag = diagonal(original);
    for (const char* codec : {"meshopt", "draco"}) {
        const fs::path out = work_dir() / (std::string("WaterBottle.") + codec + ".glb");
        run_cli(exe, std::string(codec) + " \"" + (corpus() / model).string() + "\" \"" + out.string() + "\"");
        const auto ours = triangles_of(compile_file(out));
        INFO(codec << ": " << ours.size() << " triangles, original " << original.size());
        REQUIRE(ours.size() == original.size());
        const Match m = match_triangles(ours, original, diag / 16383 * 2, 2.0 / 127);
        INFO("max position error " << m.max_position_error << ", normal " << m.max_normal_error);
        CHECK(m.unmatched == 0);
    }
}
