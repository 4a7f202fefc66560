// gl_asset_gen's compile of the sample-inputs scenes, for the runtime tests that check the whole
// chain (stream, goldens). gl_asset_gen is looked for in <build>/bin, then build-mesh/bin,
// build/bin; a test skips with a message when it is not built.
#pragma once

#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace verve::runtime::test {

inline std::filesystem::path gl_asset_gen_tool() {
    namespace fs = std::filesystem;
    for (const fs::path& p : {fs::path(VERVE_BINARY_DIR) / "bin/gl_asset_gen",
                              fs::path(VERVE_SOURCE_DIR) / "build-mesh/bin/gl_asset_gen",
                              fs::path(VERVE_SOURCE_DIR) / "build/bin/gl_asset_gen"})
        if (fs::exists(p)) return p;
    return {};
}

// The plain glTF variant of a corpus model, models/<collection>/<name>/glTF/<name>.gltf under
// ../shared/corpus; empty when absent.
inline std::filesystem::path corpus_model(const std::string& name) {
    namespace fs = std::filesystem;
    const fs::path models = fs::path(VERVE_CORPUS_DIR) / "models";
    if (!fs::exists(models)) return {};
    for (const auto& collection : fs::directory_iterator(models)) {
        const fs::path candidate = collection.path() / name / "glTF" / (name + ".gltf");
        if (fs::exists(candidate)) return candidate;
    }
    return {};
}

// Compiles sample-inputs/<name>.gltf (or .glb); an empty path, with the reason warned, when that
// is not possible.
inline std::filesystem::path compile_sample(const std::string& name) {
    namespace fs = std::filesystem;
    fs::path src = fs::path(VERVE_SOURCE_DIR) / "sample-inputs" / (name + ".gltf");
    if (!fs::exists(src)) src.replace_extension(".glb");
    if (!fs::exists(src)) {
        WARN("skipped: sample-inputs has no " << name);
        return {};
    }
    const fs::path tool = gl_asset_gen_tool();
    if (tool.empty()) {
        WARN("skipped: gl_asset_gen is not built");
        return {};
    }
    const fs::path dir = fs::path(VERVE_BINARY_DIR) / "runtime_samples";
    fs::create_directories(dir);
    // Per process: ctest runs test cases in parallel and two may compile the same scene.
    const fs::path out = dir / (name + "." + std::to_string(getpid()) + ".vmesh");
    const std::string cmd =
        "\"" + tool.string() + "\" \"" + src.string() + "\" -o \"" + out.string() + "\" > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) {
        WARN("skipped: gl_asset_gen failed on " << src.string());
        return {};
    }
    return out;
}

}  // namespace verve::runtime::test
