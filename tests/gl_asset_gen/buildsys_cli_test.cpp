// gl_asset_gen for build systems, through the real executable: depfiles that Make and Ninja read,
// byte-identical output across runs and --jobs, a SIGKILL mid-write leaving no partial file,
// refused hostile URIs, batch mode with a failing asset, and the --emit-ninja graph run by ninja.
#include <catch2/catch.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "buildsys_support.h"
#include "test_gltf.h"

namespace fs = std::filesystem;
namespace test = verve::gl_asset_gen::test;

extern char** environ;

namespace {

const std::string kExe = GL_ASSET_GEN_EXE;

int gag(const std::string& args, const fs::path& cwd, std::string* out = nullptr) {
    return test::shell(test::quote(kExe) + " " + args, out, cwd);
}

bool ninja_available() {
    return test::shell("command -v ninja") == 0;
}

// A flat grid of n x n quads with normals and UVs, its buffer in grid.bin: a large input (its
// compiled output is megabytes), for the kill test.
void write_grid(const fs::path& dir, std::uint32_t n) {
    test::Bin bin;
    std::vector<float> pos, nrm, uv;
    std::vector<std::uint32_t> idx;
    for (std::uint32_t y = 0; y <= n; ++y) {
        for (std::uint32_t x = 0; x <= n; ++x) {
            pos.insert(pos.end(), {static_cast<float>(x), static_cast<float>(y),
                                   0.001f * static_cast<float>((x * 7 + y * 13) % 17)});
            nrm.insert(nrm.end(), {0, 0, 1});
            uv.insert(uv.end(),
                      {static_cast<float>(x) / static_cast<float>(n), static_cast<float>(y) / static_cast<float>(n)});
        }
    }
    for (std::uint32_t y = 0; y < n; ++y) {
        for (std::uint32_t x = 0; x < n; ++x) {
            const std::uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
            idx.insert(idx.end(), {a, b, d, a, d, c});
        }
    }
    const auto op = bin.append(pos), on = bin.append(nrm), ou = bin.append(uv), oi = bin.append(idx);
    const auto v = static_cast<std::uint64_t>(n + 1) * (n + 1);
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", "grid.bin"}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", op}, {"byteLength", pos.size() * 4}},
                        {{"buffer", 0}, {"byteOffset", on}, {"byteLength", nrm.size() * 4}},
                        {{"buffer", 0}, {"byteOffset", ou}, {"byteLength", uv.size() * 4}},
                        {{"buffer", 0}, {"byteOffset", oi}, {"byteLength", idx.size() * 4}}};
    j["accessors"] = {{{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", v},
                       {"type", "VEC3"},
                       {"min", {0, 0, 0}},
                       {"max", {n, n, 0.016}}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", v}, {"type", "VEC3"}},
                      {{"bufferView", 2}, {"componentType", 5126}, {"count", v}, {"type", "VEC2"}},
                      {{"bufferView", 3}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}}};
    j["meshes"] = {
        {{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}}}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    test::write_text(dir / "grid.gltf", j.dump());
    test::write_bytes(dir / "grid.bin", bin.bytes);
}

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

TEST_CASE("buildsys cli: the depfile names the output and every file read, escaped, and ninja reads it", "[buildsys]") {
    const fs::path dir = test::fresh_dir("cli_depfile");
    fs::copy(fs::path(VERVE_SOURCE_DIR) / "sample-inputs", dir / "my assets#1", fs::copy_options::recursive);
    REQUIRE(gag("'my assets#1/mixed_materials.gltf' -o out.vmesh --depfile out.vmesh.d", dir) == 0);
    const std::string d = test::read_text(dir / "out.vmesh.d");
    INFO(d);
    CHECK(d.rfind("out.vmesh: \\\n  my\\ assets\\#1/mixed_materials.gltf \\\n", 0) == 0);
    for (const char* f : {"mixed_materials.bin", "textures/mixed_base.png", "textures/mixed_mr.png",
                          "textures/mixed_normal.png", "textures/mixed_emissive.png"}) {
        CHECK(d.find("  my\\ assets\\#1/" + std::string(f)) != std::string::npos);
    }
    CHECK(std::count(d.begin(), d.end(), '\n') == 7);  // the rule line and six dependencies
    CHECK(entries(dir) == std::vector<std::string>{"my assets#1", "out.vmesh", "out.vmesh.d"});

    if (!ninja_available()) {
        WARN("SKIPPED the ninja half: ninja is not installed");
        return;
    }
    test::write_text(dir / "build.ninja", "rule gag\n  command = " + kExe +
                                              " $in -o $out --depfile $out.d\n  depfile = $out.d\n  deps = gcc\n"
                                              "build out.vmesh: gag my$ assets#1/mixed_materials.gltf\n");
    std::string out;
    REQUIRE(test::shell("ninja", &out, dir) == 0);
    CHECK(test::shell("ninja -n", &out, dir) == 0);
    CHECK(out.find("no work to do") != std::string::npos);
    REQUIRE(test::shell("ninja -t deps out.vmesh", &out, dir) == 0);
    CHECK(out.find("my assets#1/textures/mixed_normal.png") != std::string::npos);
    REQUIRE(test::shell("touch 'my assets#1/textures/mixed_normal.png' && ninja -n", &out, dir) == 0);
    CHECK(out.find("[1/1]") != std::string::npos);
}

TEST_CASE("buildsys cli: two runs, and --jobs 1 against --jobs 2, give identical bytes (samples)", "[buildsys]") {
    const fs::path dir = test::fresh_dir("cli_determinism");
    for (const auto& e : fs::directory_iterator(fs::path(VERVE_SOURCE_DIR) / "sample-inputs")) {
        if (e.path().extension() != ".gltf" && e.path().extension() != ".glb") continue;
        const std::string in = test::quote(e.path().string());
        REQUIRE(gag(in + " -o a.vmesh --jobs 1", dir) == 0);
        REQUIRE(gag(in + " -o b.vmesh --jobs 2", dir) == 0);
        REQUIRE(gag(in + " -o c.vmesh", dir) == 0);
        INFO(e.path().filename());
        const auto a = test::read_bytes(dir / "a.vmesh");
        CHECK(a.size() > 0);
        CHECK(a == test::read_bytes(dir / "b.vmesh"));
        CHECK(a == test::read_bytes(dir / "c.vmesh"));
    }
}

TEST_CASE("buildsys cli: SIGKILL at any moment leaves no output, or the previous one, and no temporary", "[buildsys]") {
    const fs::path dir = test::fresh_dir("cli_kill");
    write_grid(dir, 300);  // 90,601 vertices, 180,000 triangles
    const fs::path out = dir / "grid.vmesh";
    const auto start = std::chrono::steady_clock::now();
    // Float32 streams: a large output (5 MB), so that kills land inside the write as well.
    REQUIRE(gag("grid.gltf -o grid.vmesh --geometry raw", dir) == 0);
    const auto full = std::chrono::steady_clock::now() - start;
    const auto complete = test::read_bytes(out);
    REQUIRE(complete.size() > 1000000);
    const std::vector<std::uint8_t> previous = {'p', 'r', 'e', 'v'};

    std::mt19937 rng(5);
    std::uniform_real_distribution<double> when(0.0, 1.2);
    int untouched = 0, finished = 0;
    for (int i = 0; i < 14; ++i) {
        const bool had_previous = i % 2 == 1;
        if (had_previous)
            test::write_bytes(out, previous);
        else
            fs::remove(out);
        const std::string in = (dir / "grid.gltf").string(), o = out.string();
        char* argv[] = {const_cast<char*>(kExe.c_str()),
                        const_cast<char*>(in.c_str()),
                        const_cast<char*>("-o"),
                        const_cast<char*>(o.c_str()),
                        const_cast<char*>("--geometry"),
                        const_cast<char*>("raw"),
                        nullptr};
        pid_t pid = 0;
        REQUIRE(::posix_spawn(&pid, kExe.c_str(), nullptr, nullptr, argv, environ) == 0);
        std::this_thread::sleep_for(std::chrono::duration_cast<std::chrono::microseconds>(full * when(rng)));
        ::kill(pid, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        INFO("kill " << i);
        std::vector<std::string> expected = {"grid.bin", "grid.gltf"};
        if (fs::exists(out)) {
            const auto now = test::read_bytes(out);
            const bool intact = now == complete || (had_previous && now == previous);
            CHECK(intact);
            (now == complete ? finished : untouched) += 1;
            expected.push_back("grid.vmesh");
        } else {
            CHECK_FALSE(had_previous);  // a previous output is never removed
            ++untouched;
        }
        CHECK(entries(dir) == expected);  // no temporary left behind
    }
    WARN("kill test: " << untouched << " runs killed before the rename, " << finished << " completed");
}

TEST_CASE("buildsys cli: a URI escaping the asset's directory is refused, nothing written", "[buildsys]") {
    const fs::path dir = test::fresh_dir("cli_escape");
    auto j = test::quad_document();
    test::write_bytes(dir / "secret.bin", test::unbase64(j["buffers"][0]["uri"].get<std::string>().substr(37)));
    j["buffers"][0]["uri"] = "../secret.bin";
    test::write_text(dir / "asset/escape.gltf", j.dump());
    std::string out;
    CHECK(gag("asset/escape.gltf -o out.vmesh", dir, &out) == 1);
    CHECK(out.find("asset/escape.gltf: error[UriEscapesRoot]: /buffers/0/uri") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out.vmesh"));
    // Allowed explicitly, the same file compiles.
    CHECK(gag("asset/escape.gltf -o out.vmesh --allow-root .", dir, &out) == 0);
    CHECK(gag("asset/escape.gltf -o out.vmesh --allow-root . --max-memory 1K", dir, &out) == 1);
    CHECK(out.find("error[MemoryLimit]") != std::string::npos);
    CHECK(gag("asset/escape.gltf -o out.vmesh --max-memory lots", dir, &out) == 2);
}

TEST_CASE("buildsys cli: batch compiles the others when one fails, reports each, exits 1", "[buildsys]") {
    const fs::path dir = test::fresh_dir("cli_batch");
    fs::copy(fs::path(VERVE_SOURCE_DIR) / "sample-inputs", dir / "in", fs::copy_options::recursive);
    test::write_text(dir / "in/bad/truncated.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"buffers\": [");
    std::string out;
    CHECK(gag("batch in --out-dir out --jobs 2 --report report.json", dir, &out) == 1);
    CHECK(out.find("in/bad/truncated.gltf: error[") != std::string::npos);
    CHECK(out.find("7 assets, 6 ok, 1 failed") != std::string::npos);
    const auto report = nlohmann::json::parse(test::read_text(dir / "report.json"));
    CHECK(report["failed"] == 1);
    for (const auto& r : report["results"]) {
        const bool bad = r["input"] == "in/bad/truncated.gltf";
        CHECK(r["status"] == (bad ? "failed" : "ok"));
        if (!bad) {
            CHECK(r["output_bytes"].get<std::uint64_t>() == fs::file_size(dir / r["output"].get<std::string>()));
            CHECK(r["seconds"].get<double>() >= 0);
        }
    }
    // The same bytes as compiling one asset on its own.
    REQUIRE(gag("in/mixed_materials.gltf -o single.vmesh", dir) == 0);
    CHECK(test::read_bytes(dir / "single.vmesh") == test::read_bytes(dir / "out/mixed_materials.vmesh"));
    CHECK(gag("batch @missing.txt --out-dir out", dir) == 2);
}

TEST_CASE("buildsys cli: --emit-ninja writes a graph that ninja runs, incrementally", "[buildsys]") {
    if (!ninja_available()) {
        WARN("SKIPPED: ninja is not installed");
        return;
    }
    const fs::path dir = test::fresh_dir("cli_emit_ninja");
    fs::copy(fs::path(VERVE_SOURCE_DIR) / "sample-inputs", dir / "in", fs::copy_options::recursive);
    test::write_text(dir / "in/bad.gltf", "{ broken");
    REQUIRE(gag("batch in --out-dir out --emit-ninja graph/assets.ninja --max-texture-size 64", dir) == 0);
    const std::string graph = test::read_text(dir / "graph/assets.ninja");
    REQUIRE(gag("batch in --out-dir out --emit-ninja graph/again.ninja --max-texture-size 64", dir) == 0);
    CHECK(graph == test::read_text(dir / "graph/again.ninja"));  // deterministic
    std::string out;
    // -k 0: the broken asset fails its action, every other action still runs.
    CHECK(test::shell("ninja -f assets.ninja -k 0", &out, dir / "graph") != 0);
    CHECK(out.find("bad.gltf: error[") != std::string::npos);
    for (const char* name : {"area_light", "hierarchy", "instanced_grid", "mixed_materials", "morph_cube", "shadow"}) {
        REQUIRE(fs::exists(dir / "out" / (std::string(name) + ".vmesh")));
    }
    REQUIRE(gag("in/mixed_materials.gltf -o single.vmesh --max-texture-size 64", dir) == 0);
    CHECK(test::read_bytes(dir / "single.vmesh") == test::read_bytes(dir / "out/mixed_materials.vmesh"));
    fs::remove(dir / "in/bad.gltf");
    REQUIRE(gag("batch in --out-dir out --emit-ninja graph/assets.ninja --max-texture-size 64", dir) == 0);
    REQUIRE(test::shell("ninja -f assets.ninja", &out, dir / "graph") == 0);
    CHECK(out.find("no work to do") != std::string::npos);
    REQUIRE(test::shell("touch ../in/textures/mixed_base.png && ninja -f assets.ninja", &out, dir / "graph") == 0);
    CHECK(out.find("[1/1] gl_asset_gen ../in/mixed_materials.gltf") != std::string::npos);
}
