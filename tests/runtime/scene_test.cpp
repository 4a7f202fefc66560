#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "scratch_dir.h"
#include "test_scenes.h"
#include "verve/formats/file_io.h"
#include "verve/runtime/scene.h"

using namespace verve;
using namespace verve::runtime;

TEST_CASE("constant environment is valid and its SH give the radiance back", "[scene]") {
    const venv::Environment env = constant_environment(0.5f, 8);
    REQUIRE(venv::validate(env).ok());
    CHECK(env.levels.size() == 4);
    CHECK(env.sh[0][0] * 0.2820948f == Approx(0.5f));
}

TEST_CASE("test scenes are valid vmesh models", "[scene]") {
    for (const vmesh::Mesh& m : {test::mixed_materials(), test::cube_on_floor(), test::instanced_grid(),
                                 test::morph_cube(), test::furnace_spheres(6), test::near_and_far()}) {
        const auto ok = vmesh::validate(m);
        INFO((ok.ok() ? std::string() : ok.error().message));
        CHECK(ok.ok());
    }
    CHECK(ltc::validate(test::cosine_ltc()).ok());
}

TEST_CASE("loading reports I/O and format errors with codes and exit codes", "[scene]") {
    const auto missing = load_mesh("/nonexistent/model.vmesh");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().code == "IoError");
    CHECK(missing.error().exit == diag::ExitCode::Io);

    const auto dir = verve::test_support::scratch_dir("runtime_scene_test");
    auto bytes = vmesh::write(test::cube_on_floor());
    REQUIRE(bytes.ok());
    REQUIRE(fmt::write_file_atomic(dir / "ok.vmesh", *bytes).ok());
    const auto good = load_mesh(dir / "ok.vmesh");
    REQUIRE(good.ok());
    CHECK(good->nodes.size() == 2);
    (*bytes)[bytes->size() / 2] ^= 0x55;
    REQUIRE(fmt::write_file_atomic(dir / "bad.vmesh", *bytes).ok());
    const auto bad = load_mesh(dir / "bad.vmesh");
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().exit == diag::ExitCode::InvalidInput);
    CHECK(bad.error().code == "BadChecksum");
    // The reader's own error, whole: its file and byte offset too, not folded into the message.
    const auto expected = vmesh::read(*bytes);
    REQUIRE_FALSE(expected.ok());
    CHECK(bad.error().file == (dir / "bad.vmesh").string());
    CHECK(bad.error().offset == expected.error().offset);
    CHECK(bad.error().message == expected.error().message);
    CHECK(missing.error().file == "/nonexistent/model.vmesh");
    CHECK_FALSE(missing.error().offset.has_value());
    const auto not_venv = load_environment(dir / "ok.vmesh");
    REQUIRE_FALSE(not_venv.ok());
    CHECK(not_venv.error().code == "BadMagic");
    std::filesystem::remove_all(dir);
}
