// Batch planning, the JSON summary and the emitted Ninja graph (batch.h), without the CLI.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "buildsys_support.h"
#include "test_gltf.h"
#include "verve/gl_asset_gen/batch/batch.h"

namespace fs = std::filesystem;
using namespace verve::gl_asset_gen;

TEST_CASE("batch: directories keep their subdirectories, lists and files their names", "[batch]") {
    const fs::path dir = test::fresh_dir("batch_plan");
    const std::string quad = test::quad_document().dump();
    test::write_text(dir / "lib/b/scene.gltf", quad);
    test::write_text(dir / "lib/a/scene.GLTF", quad);
    test::write_text(dir / "lib/a/notes.txt", "not an asset");
    test::write_text(dir / "one.gltf", quad);
    test::write_text(dir / "list.txt", "# assets\n\n" + (dir / "one.gltf").string() + "\n");

    auto items = plan_batch({(dir / "lib").string(), "@" + (dir / "list.txt").string()}, dir / "out");
    REQUIRE(items);
    REQUIRE(items->size() == 3);
    CHECK((*items)[0].output == dir / "out/a/scene.vmesh");
    CHECK((*items)[1].output == dir / "out/b/scene.vmesh");
    CHECK((*items)[2].input == dir / "one.gltf");
    CHECK((*items)[2].output == dir / "out/one.vmesh");

    const auto collision =
        plan_batch({(dir / "lib/a/scene.GLTF").string(), (dir / "lib/b/scene.gltf").string()}, dir / "out");
    REQUIRE_FALSE(collision);
    CHECK(collision.error().code == "BatchOutputCollision");
    const auto missing = plan_batch({(dir / "nope.gltf").string()}, dir / "out");
    REQUIRE_FALSE(missing);
    CHECK(missing.error().code == "BatchNoInput");
}

TEST_CASE("batch: a failing asset does not stop the others, and the summary says which", "[batch]") {
    const fs::path dir = test::fresh_dir("batch_run");
    test::write_text(dir / "in/good.gltf", test::quad_document().dump());
    auto bad = test::quad_document();
    bad["buffers"][0]["uri"] = "../../escape.bin";
    test::write_text(dir / "in/bad.gltf", bad.dump());
    test::write_text(dir / "in/broken.gltf", "{ not json");
    auto items = plan_batch({(dir / "in").string()}, dir / "out");
    REQUIRE(items);
    std::size_t calls = 0;
    const auto results = run_batch(
        *items,
        [] {
            Options o;
            o.jobs = 2;
            return o;
        }(),
        [&](std::size_t, const BatchResult&) { ++calls; });
    CHECK(calls == 3);
    const auto report = nlohmann::json::parse(batch_report_json(*items, results));
    CHECK(report["assets"] == 3);
    CHECK(report["failed"] == 2);
    std::map<std::string, nlohmann::json> by_name;
    for (const auto& r : report["results"]) by_name[fs::path(r["input"].get<std::string>()).filename().string()] = r;
    CHECK(by_name["good.gltf"]["status"] == "ok");
    CHECK(by_name["good.gltf"]["output_bytes"].get<std::uint64_t>() == fs::file_size(dir / "out/good.vmesh"));
    CHECK(by_name["good.gltf"]["input_bytes"].get<std::uint64_t>() == fs::file_size(dir / "in/good.gltf"));
    CHECK(by_name["bad.gltf"]["status"] == "failed");
    CHECK(by_name["bad.gltf"]["exit_code"] == 1);
    CHECK(by_name["bad.gltf"]["codes"] == nlohmann::json::array({"UriEscapesRoot"}));
    CHECK(by_name["broken.gltf"]["status"] == "failed");
    CHECK(by_name["broken.gltf"]["errors"].get<int>() >= 1);
    CHECK_FALSE(fs::exists(dir / "out/bad.vmesh"));
}

TEST_CASE("batch: the Ninja graph is deterministic and names every input of each action", "[batch]") {
    const fs::path dir = test::fresh_dir("batch_ninja");
    fs::copy(fs::path(VERVE_SOURCE_DIR) / "sample-inputs", dir / "in my assets", fs::copy_options::recursive);
    auto items = plan_batch(
        {(dir / "in my assets/mixed_materials.gltf").string(), (dir / "in my assets/hierarchy.glb").string()},
        dir / "out");
    REQUIRE(items);
    const auto a = ninja_file(*items, dir / "bin/gl_asset_gen", {"--no-optimize"}, dir, Options{});
    const auto b = ninja_file(*items, dir / "bin/gl_asset_gen", {"--no-optimize"}, dir, Options{});
    REQUIRE(a);
    REQUIRE(b);
    CHECK(*a == *b);
    CHECK(a->find("build out/mixed_materials.vmesh: gl_asset_gen in$ my$ assets/mixed_materials.gltf | "
                  "in$ my$ assets/mixed_materials.bin in$ my$ assets/textures/mixed_base.png") != std::string::npos);
    CHECK(a->find("  in_q = 'in my assets/mixed_materials.gltf'") != std::string::npos);
    CHECK(a->find("tool = './bin/gl_asset_gen'") == std::string::npos);  // "bin/..." has a slash already
    CHECK(a->find("tool = 'bin/gl_asset_gen'") != std::string::npos);
    CHECK(a->find("flags = '--no-optimize'") != std::string::npos);
    CHECK(a->find(dir.string()) == std::string::npos);  // no absolute paths
}
