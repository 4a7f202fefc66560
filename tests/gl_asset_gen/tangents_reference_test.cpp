// Generated tangents against the MikkTSpace reference (npm `mikktspace`, the reference algorithm
// built to WebAssembly) on DamagedHelmet: every component within 1e-3 for at least 99.9% of the
// triangle corners (each corner is one vertex of the unwelded mesh the reference sees).
//
// The reference file is made by oracle/mikktspace_reference.cjs (see its header). This test looks
// for it at $VERVE_MIKKTSPACE_REFERENCE, else at <build>/gl_asset_gen/DamagedHelmet.tangents.bin;
// if it is absent but node and the mikktspace package are available (NODE_PATH, or
// oracle/node_modules), it writes it there first; otherwise it skips with a message.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>

#include "corpus.h"
#include "process.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/geometry/tangents.h"
#include "verve/gl_asset_gen/load/load.h"

using namespace verve::gl_asset_gen;
namespace fs = std::filesystem;

namespace {

fs::path reference_path() {
    if (const char* env = std::getenv("VERVE_MIKKTSPACE_REFERENCE")) return env;
    return fs::path(VERVE_BINARY_DIR) / "gl_asset_gen" / "DamagedHelmet.tangents.bin";
}

bool try_make_reference(const fs::path& model, const fs::path& out) {
    const fs::path oracle = fs::path(VERVE_SOURCE_DIR) / "tests/gl_asset_gen/oracle";
    std::string node_path = std::getenv("NODE_PATH") ? std::getenv("NODE_PATH") : "";
    if (fs::exists(oracle / "node_modules/mikktspace")) node_path = (oracle / "node_modules").string();
    if (node_path.empty() || verve::test_support::shell("node --version") != 0) return false;
    fs::create_directories(out.parent_path());
    using verve::test_support::quote;
    const std::string cmd = "NODE_PATH=" + quote(node_path) + " node " +
                            quote((oracle / "mikktspace_reference.cjs").string()) + " " + quote(model.string()) + " " +
                            quote(out.string());
    return verve::test_support::shell(cmd) == 0 && fs::exists(out);
}

}  // namespace

TEST_CASE("tangents: MikkTSpace reference on DamagedHelmet", "[tangents][golden]") {
    const fs::path sub = "models/khronos/DamagedHelmet/glTF/DamagedHelmet.gltf";
    VERVE_REQUIRE_CORPUS(sub);
    const fs::path model = test::corpus() / sub;
    const fs::path ref_path = reference_path();
    if (!fs::exists(ref_path) && !try_make_reference(model, ref_path)) {
        WARN("SKIPPED: no MikkTSpace reference at "
             << ref_path.string() << " (make it with tests/gl_asset_gen/oracle/mikktspace_reference.cjs)");
        return;
    }
    const auto ref_bytes = verve::fmt::read_file(ref_path);
    REQUIRE(ref_bytes);
    REQUIRE(ref_bytes->size() >= 8);
    REQUIRE(std::memcmp(ref_bytes->data(), "VTAN", 4) == 0);
    std::uint32_t corners = 0;
    std::memcpy(&corners, ref_bytes->data() + 4, 4);
    REQUIRE(ref_bytes->size() == 8 + std::size_t{corners} * 16);
    std::vector<float> ref(std::size_t{corners} * 4);
    std::memcpy(ref.data(), ref_bytes->data() + 8, ref.size() * 4);

    verve::diag::Reporter r;
    LoadFailure failure;
    auto doc = load(model, r, failure);
    REQUIRE(doc);
    const auto& prim = doc->model.meshes[0].primitives[0];
    auto pos = read_accessor(*doc, prim.attributes.at("POSITION"), "/p");
    auto nrm = read_accessor(*doc, prim.attributes.at("NORMAL"), "/n");
    auto uv = read_accessor(*doc, prim.attributes.at("TEXCOORD_0"), "/t");
    auto idx = read_indices(*doc, prim.indices, "/i");
    REQUIRE((pos && nrm && uv && idx));
    REQUIRE(idx->size() == corners);
    const auto mine = mikktspace_corner_tangents(pos->values, nrm->values, uv->values, *idx);

    std::size_t within = 0;
    double worst = 0;
    for (std::size_t c = 0; c < corners; ++c) {
        double err = 0;
        for (std::size_t k = 0; k < 4; ++k) err = std::max(err, std::abs(double{mine[c * 4 + k]} - ref[c * 4 + k]));
        worst = std::max(worst, err);
        if (err <= 1e-3) ++within;
    }
    const double share = static_cast<double>(within) / corners;
    WARN("DamagedHelmet: " << within << " of " << corners << " corners (" << share * 100
                           << "%) within 1e-3 of the MikkTSpace reference; largest difference " << worst);
    CHECK(share >= 0.999);
}
