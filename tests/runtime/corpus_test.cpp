// Previews of corpus models: ../shared/corpus glTF compiled by gl_asset_gen (when built beside
// us), rendered by vpreview without GL errors. Skipped with a message when either is missing.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include "verve/runtime/image.h"

namespace fs = std::filesystem;

namespace {

fs::path find_model(const std::string& name) {
    // The plain glTF variant of the model (models/<collection>/<Name>/glTF/<Name>.gltf).
    const fs::path models = fs::path(VERVE_CORPUS_DIR) / "models";
    if (!fs::exists(models)) return {};
    for (const auto& collection : fs::directory_iterator(models)) {
        const fs::path candidate = collection.path() / name / "glTF" / (name + ".gltf");
        if (fs::exists(candidate)) return candidate;
    }
    return {};
}

fs::path gl_asset_gen() {
    for (const fs::path& p : {fs::path(VERVE_BINARY_DIR) / "bin/gl_asset_gen", fs::path(VERVE_SOURCE_DIR) / "build-mesh/bin/gl_asset_gen",
                             fs::path(VERVE_SOURCE_DIR) / "build/bin/gl_asset_gen"})
        if (fs::exists(p)) return p;
    return {};
}

void preview(const std::string& name) {
    const fs::path model = find_model(name);
    if (model.empty()) {
        WARN("skipped: " << name << " is not in " << VERVE_CORPUS_DIR);
        return;
    }
    const fs::path tool = gl_asset_gen();
    if (tool.empty()) {
        WARN("skipped: gl_asset_gen is not built (needed to compile " << model.string() << ")");
        return;
    }
    const fs::path dir = fs::path(VERVE_BINARY_DIR) / "runtime_corpus";
    fs::create_directories(dir);
    const fs::path vmesh = dir / (name + ".vmesh"), png = dir / (name + ".png");
    const std::string compile = "\"" + tool.string() + "\" \"" + model.string() + "\" -o \"" + vmesh.string() + "\" > \"" +
                                (dir / (name + ".gen.log")).string() + "\" 2>&1";
    if (std::system(compile.c_str()) != 0 || !fs::exists(vmesh)) {
        WARN("skipped: gl_asset_gen could not compile " << model.string() << " (see " << (dir / (name + ".gen.log")).string() << ")");
        return;
    }
    const std::string render = std::string("\"") + VPREVIEW_EXE + "\" \"" + vmesh.string() + "\" --size 128x128 -o \"" +
                               png.string() + "\" > \"" + (dir / (name + ".log")).string() + "\" 2>&1";
    const int rc = std::system(render.c_str());
    INFO("vpreview log: " << (dir / (name + ".log")).string());
    REQUIRE(rc == 0);
    auto img = verve::runtime::read_png(png);
    REQUIRE(img.ok());
    CHECK(img->width == 128);
    // Something was drawn over the background.
    std::size_t distinct = 0;
    for (std::size_t i = 4; i < img->rgba.size(); i += 4)
        if (img->rgba[i] != img->rgba[0] || img->rgba[i + 1] != img->rgba[1] || img->rgba[i + 2] != img->rgba[2]) ++distinct;
    CHECK(distinct > 500);
}

}  // namespace

TEST_CASE("corpus preview: ReciprocatingSaw", "[corpus]") { preview("ReciprocatingSaw"); }
TEST_CASE("corpus preview: DamagedHelmet", "[corpus]") { preview("DamagedHelmet"); }
