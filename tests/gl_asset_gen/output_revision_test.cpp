// The provenance policy (output/provenance.h): the bytes gl_asset_gen writes are pinned to its
// version, so that a build cache keyed on the provenance cannot serve a stale file.
//
// A fixed set of compilations (the sample scenes with the default options, and a few option sets
// that take other paths) is hashed (xxh64 of each written .vmesh) and compared with
// golden/output_revision.json, which records the hashes under kGeneratorVersion. A changed byte
// with the same version fails: bump kGeneratorVersion, then regenerate (VERVE_REGENERATE_GOLDENS=1),
// which records the new hashes, and refuses to while the version is still the recorded one.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "regenerate_goldens.h"
#include "verve/formats/container.h"
#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace fs = std::filesystem;

namespace {

const fs::path kRecord = fs::path(VERVE_SOURCE_DIR) / "tests/gl_asset_gen/golden/output_revision.json";

struct Compilation {
    std::string name;  // the record's key: the input and the options, as on the command line
    std::string input;
    Options options;
};

std::vector<Compilation> compilations() {
    std::vector<Compilation> out;
    for (const char* input : {"area_light.gltf", "hierarchy.glb", "instanced_grid.gltf", "mixed_materials.gltf",
                              "morph_cube.gltf", "shadow.gltf"})
        out.push_back({input, input, Options{}});
    Options png;
    png.texture_codec = TextureCodec::Png;
    png.max_texture_size = 4;
    out.push_back({"mixed_materials.gltf --texture-encoding png --max-texture-size 4", "mixed_materials.gltf", png});
    Options raw;
    raw.texture_codec = TextureCodec::Raw;
    raw.geometry.level = GeometryLevel::Raw;
    raw.optimize = false;
    out.push_back(
        {"mixed_materials.gltf --texture-encoding raw --geometry raw --no-optimize", "mixed_materials.gltf", raw});
    Options morph;
    morph.morph_precision = MorphPrecision::F32;
    morph.morph_atlas_width = 64;
    morph.geometry.level = GeometryLevel::Quantized;
    out.push_back({"morph_cube.gltf --morph-precision f32 --morph-atlas-width 64 --geometry quantized",
                   "morph_cube.gltf", morph});
    Options flat;
    flat.flatten_instances = true;
    flat.keep_nodes = true;
    flat.keep_submeshes = true;
    out.push_back({"hierarchy.glb --flatten-instances --keep-nodes --keep-submeshes", "hierarchy.glb", flat});
    return out;
}

// The xxh64 of what run() writes, as 16 hex digits.
std::string output_hash(const Compilation& c, const std::string& file_name) {
    const fs::path out = fs::path(VERVE_BINARY_DIR) / ("output_revision_" + file_name + ".vmesh");
    verve::diag::Reporter r;
    const auto result = run(fs::path(VERVE_SOURCE_DIR) / "sample-inputs" / c.input, out, c.options, std::nullopt, r);
    INFO(c.name);
    REQUIRE(result.exit == verve::diag::ExitCode::Ok);
    const auto bytes = verve::fmt::read_file(out);
    REQUIRE(bytes);
    fs::remove(out);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(verve::fmt::checksum(*bytes)));
    return hex;
}

std::map<std::string, std::string> hashes_now() {
    std::map<std::string, std::string> out;
    const auto all = compilations();
    for (std::size_t i = 0; i < all.size(); ++i) out[all[i].name] = output_hash(all[i], std::to_string(i));
    return out;
}

}  // namespace

TEST_CASE("output revision: the written bytes are the ones recorded under kGeneratorVersion", "[provenance]") {
    const auto now = hashes_now();
    std::ifstream in(kRecord);
    REQUIRE(in);
    const nlohmann::json record = nlohmann::json::parse(in);
    const std::string recorded_version = record.at("generator_version");
    const auto recorded = record.at("outputs").get<std::map<std::string, std::string>>();

    if (verve::test_support::regenerate_goldens()) {
        // New bytes under the recorded version would be exactly the stale provenance this test
        // exists to prevent: regenerating needs a bump first.
        if (recorded_version == kGeneratorVersion && recorded != now)
            FAIL("the output bytes changed: bump kGeneratorVersion (output/provenance.h) before regenerating");
        nlohmann::ordered_json j;
        j["generator_version"] = kGeneratorVersion;
        j["outputs"] = now;
        std::ofstream(kRecord) << j.dump(2) << "\n";
        WARN("regenerated " << kRecord.string());
        return;
    }
    INFO("kGeneratorVersion is " << kGeneratorVersion << ", the record's " << recorded_version
                                 << ": after a bump, regenerate the record (VERVE_REGENERATE_GOLDENS=1)");
    CHECK(recorded_version == kGeneratorVersion);
    CHECK(recorded.size() == now.size());
    for (const auto& [name, hash] : now) {
        INFO(name << ": the output bytes changed but kGeneratorVersion did not: bump it (output/provenance.h, "
                     "docs/contributing.md), then regenerate the record");
        REQUIRE(recorded.count(name) == 1);
        CHECK(recorded.at(name) == hash);
    }
}

TEST_CASE("options_hash: every option that changes bytes moves it, and the others change no byte", "[provenance]") {
    const Options defaults;
    const std::uint64_t base = options_hash(defaults);
    // Each output option, moved off its default (a default is hashed like any other value).
    std::vector<std::pair<const char*, Options>> moved;
    auto add = [&](const char* what, auto change) {
        Options o;
        change(o);
        moved.emplace_back(what, o);
    };
    add("max_texture_size", [](Options& o) { o.max_texture_size = 512; });
    add("texture_codec", [](Options& o) { o.texture_codec = TextureCodec::Png; });
    add("texture_quality", [](Options& o) { o.texture_quality = 79; });
    add("optimize", [](Options& o) { o.optimize = false; });
    add("flatten_instances", [](Options& o) { o.flatten_instances = true; });
    add("keep_submeshes", [](Options& o) { o.keep_submeshes = true; });
    add("keep_nodes", [](Options& o) { o.keep_nodes = true; });
    add("morph_precision", [](Options& o) { o.morph_precision = MorphPrecision::F32; });
    add("morph_atlas_width", [](Options& o) { o.morph_atlas_width = 1024; });
    add("geometry.level", [](Options& o) { o.geometry.level = GeometryLevel::Quantized; });
    add("position_bits", [](Options& o) { o.geometry.quantize.position_bits = 12; });
    add("normal_bits", [](Options& o) { o.geometry.quantize.normal_bits = 16; });
    add("tangent_bits", [](Options& o) { o.geometry.quantize.tangent_bits = 16; });
    add("uv_bits", [](Options& o) { o.geometry.quantize.uv_bits = 12; });
    add("color_bits", [](Options& o) { o.geometry.quantize.color_bits = 16; });
    add("position_budget", [](Options& o) { o.geometry.quantize.position_budget = 2e-4; });
    add("uv_budget_texels", [](Options& o) { o.geometry.quantize.uv_budget_texels = 0.5; });
    for (const auto& [what, o] : moved) {
        INFO(what);
        CHECK(options_hash(o) != base);
    }

    // The options options_hash leaves out, all moved at once: the same hash and the same bytes
    // (mixed_materials measures textures; hierarchy.glb has instances and mirrored nodes).
    Options other;
    other.measure_textures = true;
    other.strict = true;
    other.fsync = true;
    other.jobs = 1;
    other.allowed_roots = {fs::path(VERVE_BINARY_DIR)};
    other.max_memory = std::uint64_t{1} << 30;
    other.max_data_uri = std::uint64_t{1} << 20;
    CHECK(options_hash(other) == base);
    for (const char* input : {"mixed_materials.gltf", "hierarchy.glb", "morph_cube.gltf"}) {
        INFO(input);
        CHECK(output_hash({input, input, other}, "other") == output_hash({input, input, defaults}, "defaults"));
    }
}
