// The small asset library the scale-out tests convert (label `scale`): the sample inputs, an asset
// whose buffer URI leaves its directory (refused: it must fail alike everywhere), optionally a
// heavy generated mesh (a task can be killed while it is inside it: about 0.4 s of CPU), and,
// where the shared corpus exists, a few of its models (external .bin and textures, GLB, Draco,
// meshopt, morph targets).
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "buildsys_support.h"
#include "corpus.h"
#include "test_gltf.h"

namespace verve::gl_asset_gen::test {

// A wavy n x n grid (2 (n-1)^2 triangles) with normals, its buffer in an external .bin.
inline void write_heavy_grid(const std::filesystem::path& gltf, std::uint32_t n) {
    std::vector<float> pos, nrm;
    std::vector<std::uint32_t> idx;
    for (std::uint32_t y = 0; y < n; ++y) {
        for (std::uint32_t x = 0; x < n; ++x) {
            const float fx = static_cast<float>(x) / static_cast<float>(n - 1);
            const float fy = static_cast<float>(y) / static_cast<float>(n - 1);
            pos.insert(pos.end(), {fx, fy, 0.05f * std::sin(20.0f * fx) * std::cos(17.0f * fy)});
            nrm.insert(nrm.end(), {0, 0, 1});
        }
    }
    for (std::uint32_t y = 0; y + 1 < n; ++y) {
        for (std::uint32_t x = 0; x + 1 < n; ++x) {
            const std::uint32_t i = y * n + x;
            idx.insert(idx.end(), {i, i + 1, i + n + 1, i, i + n + 1, i + n});
        }
    }
    Bin bin;
    const auto op = bin.append(pos), on = bin.append(nrm), oi = bin.append(idx);
    const std::string bin_name = gltf.stem().string() + ".bin";
    write_bytes(gltf.parent_path() / bin_name, bin.bytes);
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin_name}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", op}, {"byteLength", pos.size() * 4}},
                        {{"buffer", 0}, {"byteOffset", on}, {"byteLength", nrm.size() * 4}},
                        {{"buffer", 0}, {"byteOffset", oi}, {"byteLength", idx.size() * 4}}};
    j["accessors"] = {{{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", n * n},
                       {"type", "VEC3"},
                       {"min", {0, 0, -0.05}},
                       {"max", {1, 1, 0.05}}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", n * n}, {"type", "VEC3"}},
                      {{"bufferView", 2}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}}};
    j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}}}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    write_text(gltf, j.dump());
}

// Fills `dir` (fresh) with the library; returns how many assets it holds.
inline std::size_t write_scale_library(const std::filesystem::path& dir, bool heavy) {
    namespace fs = std::filesystem;
    fs::create_directories(dir / "corpus");
    fs::copy(fs::path(VERVE_SOURCE_DIR) / "sample-inputs", dir / "samples", fs::copy_options::recursive);
    auto escape = quad_document();
    escape["buffers"][0]["uri"] = "../samples/mixed_materials.bin";  // a real file, outside its directory
    write_text(dir / "refused/escape.gltf", escape.dump());
    if (heavy) write_heavy_grid(dir / "heavy/grid.gltf", 700);
    const std::vector<std::string> picks{"models/khronos/CesiumMilkTruck", "models/khronos/BoxTexturedNonPowerOfTwo",
                                         "models/morph/AnimatedMorphCube", "models/compressed"};
    if (corpus_present("models")) {
        for (const auto& p : picks) {
            if (corpus_present(p)) {
                fs::copy(corpus() / p, dir / "corpus" / fs::path(p).filename(), fs::copy_options::recursive);
            }
        }
    } else {
        WARN("SKIPPED the corpus models: " << (corpus() / "models").string()
                                           << " is absent (the shared corpus is not checked out beside the project)");
    }
    std::size_t assets = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const auto ext = e.path().extension();
        if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) ++assets;
    }
    return assets;
}

}  // namespace verve::gl_asset_gen::test
