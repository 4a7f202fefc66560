// gl_asset_gen's compile of the sample-inputs scenes, for the runtime tests that check the whole
// chain (stream, goldens). The tool is the build's own gl_asset_gen target (VERVE_GL_ASSET_GEN_EXE,
// set by CMake); a build without it, or a compile that fails, fails the test: a broken compiler
// must never turn the chain's tests into skips.
#pragma once

#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "process.h"
#include "scratch_dir.h"

namespace verve::runtime::test {

// The gl_asset_gen this build made; the test fails when the build has none.
inline std::filesystem::path gl_asset_gen_tool() {
    const std::filesystem::path tool = VERVE_GL_ASSET_GEN_EXE;
    if (tool.empty() || !std::filesystem::exists(tool))
        FAIL("gl_asset_gen is not part of this build (VERVE_TOOLS) but the runtime's chain tests need it");
    return tool;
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
        const fs::path binary = collection.path() / name / "glTF-Binary" / (name + ".glb");
        if (fs::exists(binary)) return binary;
    }
    return {};
}

// Compiles sample-inputs/<name>.gltf (or .glb) into the build folder and returns the output's path;
// fails the test when the scene is missing or gl_asset_gen refuses it.
inline std::filesystem::path compile_sample(const std::string& name) {
    namespace fs = std::filesystem;
    fs::path src = fs::path(VERVE_SOURCE_DIR) / "sample-inputs" / (name + ".gltf");
    if (!fs::exists(src)) src.replace_extension(".glb");
    if (!fs::exists(src)) FAIL("sample-inputs has no " << name << " (scripts/make-sample-inputs writes them)");
    const fs::path tool = gl_asset_gen_tool();
    const fs::path dir = verve::test_support::scratch_dir("runtime_samples");
    // Per process: ctest runs test cases in parallel and two may compile the same scene.
    const fs::path out = dir / (name + "." + std::to_string(getpid()) + ".vmesh");
    using verve::test_support::quote;
    std::string log;
    if (verve::test_support::shell(
            verve::test_support::command(tool, quote(src.string()) + " -o " + quote(out.string())), &log) != 0)
        FAIL("gl_asset_gen failed on " << src.string() << ":\n" << log);
    return out;
}

}  // namespace verve::runtime::test
