// vinspect: JSON keys (a contract with scripts and other tools) and exit codes.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>

#include "process.h"
#include "samples.h"
#include "scratch_dir.h"
#include "verve/formats/file_io.h"
#include "verve/formats/half.h"
#include "verve/inspect/inspect.h"

using namespace verve;
using inspect::Json;
namespace fs = std::filesystem;

namespace {

Json json_of(const std::vector<std::uint8_t>& bytes, bool data = false) {
    auto j = inspect::to_json(bytes, {data});
    INFO((j.ok() ? "" : j.error().message));
    REQUIRE(j.ok());
    return *j;
}

void require_keys(const Json& j, std::initializer_list<const char*> keys) {
    for (const char* k : keys) {
        INFO("key " << k);
        CHECK(j.contains(k));
    }
}

int run(const std::string& args) {
    return verve::test_support::shell(verve::test_support::command(VINSPECT_EXE, args));
}

fs::path write_sample(const char* name, const std::vector<std::uint8_t>& bytes) {
    const fs::path dir = verve::test_support::scratch_dir("test-scratch/vinspect");
    const fs::path p = dir / name;
    REQUIRE(fmt::write_file_atomic(p, bytes).ok());
    return p;
}

}  // namespace

TEST_CASE("vinspect: vmesh JSON keys", "[vinspect]") {
    const Json j = json_of(*vmesh::write(samples::sample_mesh()));
    require_keys(j, {"format", "version", "nodes", "submeshes", "textures", "materials", "morph", "instances"});
    CHECK(j["format"] == "vmesh");
    CHECK(j["version"] == "1.1");
    require_keys(j["nodes"][0], {"name", "aabb_min", "aabb_max", "submeshes", "instance_count"});
    CHECK(j["nodes"][0]["submeshes"] == Json::array({0, 1}));
    const Json& s = j["submeshes"][0];
    require_keys(s, {"node", "material", "variant", "variant_bits", "vertex_count", "index_count", "attributes",
                     "textures", "morph_targets"});
    CHECK(s["variant"] == Json::array({"pbr", "normal_map", "emissive", "instanced"}));
    CHECK(s["attributes"] == Json::array({"position", "normal", "tangent", "uv0", "uv1"}));
    require_keys(s["textures"], {"base", "metallic_roughness", "normal", "emissive", "occlusion"});
    CHECK(j["submeshes"][1]["textures"]["normal"] == -1);
    require_keys(j["textures"][0], {"width", "height", "mips", "srgb", "encoding"});
    CHECK(j["textures"][0]["srgb"] == true);
    CHECK(j["textures"][0]["mips"] == 4);
    require_keys(j["morph"], {"targets", "atlas_width", "atlas_height", "encoding"});
    CHECK(j["morph"]["encoding"] == "rgba16f");
    CHECK(j["instances"]["count"] == 3);
    CHECK(j["instances"]["stride"] == 80);
    CHECK_FALSE(s.contains("positions"));
}

TEST_CASE("vinspect: vmesh --data adds the streams as stored", "[vinspect]") {
    const auto mesh = samples::sample_mesh();
    const Json j = json_of(*vmesh::write(mesh), true);
    const Json& s = j["submeshes"][0];
    require_keys(s, {"positions", "normals", "tangents", "uv0", "indices"});
    CHECK(s["positions"].size() == 4);
    CHECK(s["positions"][1] == Json::array({1.0, 0.0, 0.0}));
    CHECK(s["tangents"][0].size() == 4);
    CHECK(s["indices"] == Json::array({0, 1, 2, 0, 2, 3}));
    CHECK(j["submeshes"][1]["tangents"].is_null());
}

TEST_CASE("vinspect: venv JSON keys and statistics", "[vinspect]") {
    const Json j = json_of(*venv::write(samples::sample_environment()), true);
    require_keys(j, {"format", "version", "face_size", "fast", "mips", "sh", "sh_convention"});
    CHECK(j["format"] == "venv");
    CHECK(j["fast"] == true);
    REQUIRE(j["mips"].size() == 4);
    require_keys(j["mips"][0], {"size", "roughness", "samples", "min", "max", "mean", "faces"});
    CHECK(j["mips"][0]["mean"].size() == 3);
    CHECK(j["sh"].size() == 9);
    CHECK(j["sh"][0].size() == 3);
    const Json& faces = j["mips"][1]["faces"];
    CHECK(faces.size() == 6);
    CHECK(faces[0].size() == 4);     // rows
    CHECK(faces[0][0].size() == 4);  // texels in a row
    CHECK(faces[0][0][0].size() == 3);
    CHECK(j["version"] == "1.2");
    CHECK(j["radiance_scale"] == 1.0);
}

TEST_CASE("vinspect: venv statistics and texels are radiance (stored x radiance_scale)", "[vinspect]") {
    venv::Environment env = samples::sample_environment();
    const Json plain = json_of(*venv::write(env), true);
    env.radiance_scale = 16.0f;
    const Json scaled = json_of(*venv::write(env), true);
    CHECK(scaled["radiance_scale"] == 16.0);
    for (std::size_t c = 0; c < 3; ++c) {
        CHECK(double(scaled["mips"][1]["mean"][c]) == Approx(16.0 * double(plain["mips"][1]["mean"][c])));
        CHECK(double(scaled["mips"][1]["max"][c]) == 16.0 * double(plain["mips"][1]["max"][c]));
        CHECK(double(scaled["mips"][1]["faces"][0][0][0][c]) == 16.0 * double(plain["mips"][1]["faces"][0][0][0][c]));
    }
}

TEST_CASE("vinspect: the venv mean is weighted by texel solid angle", "[vinspect]") {
    // A level whose corner texels are bright: corner texels subtend less solid angle than centre
    // ones, so the weighted mean is below the plain average of texels.
    venv::Environment env = samples::sample_environment();
    env.levels.resize(1);
    env.face_size = 8;
    env.dfg = {};
    auto& level = env.levels[0];
    for (std::size_t f = 0; f < 6; ++f)
        for (std::uint32_t y = 0; y < 8; ++y)
            for (std::uint32_t x = 0; x < 8; ++x) {
                const bool corner = (x == 0 || x == 7) && (y == 0 || y == 7);
                const std::size_t base = ((f * 8 + y) * 8 + x) * 4;
                for (int c = 0; c < 3; ++c) level.texels[base + c] = fmt::float_to_half(corner ? 1.0f : 0.0f);
            }
    const Json j = json_of(*venv::write(env));
    const double mean = j["mips"][0]["mean"][0];
    CHECK(mean > 0.0);
    CHECK(mean < 4.0 / 64.0);
}

TEST_CASE("vinspect: ltc JSON keys and the table index", "[vinspect]") {
    const auto t = samples::sample_ltc();
    const Json j = json_of(*ltc::write(t), true);
    require_keys(j, {"format", "version", "size", "axes", "channels", "ltc1", "ltc2"});
    CHECK(j["format"] == "ltc");
    CHECK(j["size"] == 4);
    CHECK(j["channels"]["ltc1"] == Json::array({"m00", "m20", "m02", "m22"}));
    CHECK(j["ltc1"].size() == 16);
    CHECK(j["ltc1"][1 + 4 * 2][0].get<double>() == Approx(t.ltc1[1 + 4 * 2][0]));
}

TEST_CASE("vinspect: exit codes", "[vinspect][cli]") {
    const auto good = write_sample("good.vmesh", *vmesh::write(samples::sample_mesh()));
    auto bad_bytes = *venv::write(samples::sample_environment());
    bad_bytes[bad_bytes.size() / 2] ^= 0x10;
    const auto bad = write_sample("bad.venv", bad_bytes);
    CHECK(run("--verify " + good.string()) == 0);
    CHECK(run(good.string()) == 0);
    CHECK(run("--json --data " + good.string()) == 0);
    CHECK(run("--verify " + bad.string()) == 1);
    CHECK(run("--json " + bad.string()) == 1);
    CHECK(run("") == 2);
    CHECK(run("--bogus " + good.string()) == 2);
    CHECK(run("--data " + good.string()) == 2);
    CHECK(run("--verify " + (good.parent_path() / "missing.vmesh").string()) == 3);
    CHECK(run("--help") == 0);
}
