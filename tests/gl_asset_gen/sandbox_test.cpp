// Hostile URIs (sandbox.h): every refusal with its stable code, through resolve_uri and through
// load(), and the files tinygltf is allowed to read.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include "buildsys_support.h"
#include "test_gltf.h"
#include "verve/gl_asset_gen/load/load.h"
#include "verve/gl_asset_gen/load/sandbox.h"

namespace fs = std::filesystem;
using namespace verve::gl_asset_gen;

namespace {

// asset/ (the asset's directory) with in.bin, sub/x.bin, a+b.bin named "a b.bin", a directory,
// a FIFO and a symlink to outside/secret.bin.
// `name`: one tree per test case (ctest runs them in parallel).
fs::path make_tree(const std::string& name) {
    const fs::path root = test::fresh_dir("sandbox_" + name);
    test::write_text(root / "asset/in.bin", "1234");
    test::write_text(root / "asset/sub/x.bin", "1234");
    test::write_text(root / "asset/a b.bin", "1234");
    test::write_text(root / "outside/secret.bin", "secret");
    fs::create_directories(root / "asset/adir");
    ::mkfifo((root / "asset/pipe.bin").c_str(), 0644);
    fs::create_symlink("../outside/secret.bin", root / "asset/link.bin");
    fs::create_symlink("../outside", root / "asset/linkdir");
    return root;
}

std::string code_of(const std::string& uri, const fs::path& base, const Options& options = {}) {
    auto r = resolve_uri(uri, base, options, "m.gltf", "/buffers/0/uri");
    if (r) return "ok";
    CHECK(r.error().pointer == "/buffers/0/uri");
    CHECK(r.error().file == "m.gltf");
    return r.error().code;
}

}  // namespace

TEST_CASE("sandbox: URIs inside the asset's directory are accepted, as tinygltf will open them", "[sandbox]") {
    const fs::path root = make_tree("1"), base = root / "asset";
    auto r = resolve_uri("in.bin", base, {}, "m.gltf", "/buffers/0/uri");
    REQUIRE(r);
    CHECK(r->open_path == (base / "in.bin").string());
    CHECK(r->file_bytes == 4);
    CHECK(code_of("sub/x.bin", base) == "ok");
    CHECK(code_of("sub/../in.bin", base) == "ok");
    CHECK(code_of("./sub/x.bin", base) == "ok");
    CHECK(code_of("a+b.bin", base) == "ok");  // tinygltf decodes '+' as a space
    CHECK(code_of("a%20b.bin", base) == "ok");
    CHECK(code_of("missing.bin", base) == "ok");  // the loader reports a missing file
    CHECK(code_of(test::kPngDataUri, base) == "ok");
}

TEST_CASE("sandbox: escapes, absolute paths, schemes, special files and long data URIs are refused", "[sandbox]") {
    const fs::path root = make_tree("2"), base = root / "asset";
    CHECK(code_of("../outside/secret.bin", base) == "UriEscapesRoot");
    CHECK(code_of("sub/../../outside/secret.bin", base) == "UriEscapesRoot");
    CHECK(code_of("..%2Foutside%2Fsecret.bin", base) == "UriEscapesRoot");
    CHECK(code_of("link.bin", base) == "UriEscapesRoot");            // a symlink out
    CHECK(code_of("linkdir/secret.bin", base) == "UriEscapesRoot");  // a symlinked directory out
    CHECK(code_of("/etc/passwd", base) == "UriAbsolute");
    CHECK(code_of("%2Fetc%2Fpasswd", base) == "UriAbsolute");
    CHECK(code_of("//host/share/x.bin", base) == "UriAbsolute");
    CHECK(code_of("http://example.com/x.bin", base) == "UriScheme");
    CHECK(code_of("file:///etc/passwd", base) == "UriScheme");
    CHECK(code_of("data:text/html,<b>x</b>", base) == "UriScheme");
    CHECK(code_of("pipe.bin", base) == "UriNotAFile");
    CHECK(code_of("adir", base) == "UriNotAFile");
    CHECK(code_of("in.bin%00.png", base) == "UriInvalid");
    Options small;
    small.max_data_uri = 32;
    CHECK(code_of(test::kPngDataUri, base, small) == "DataUriTooLong");
}

TEST_CASE("sandbox: --allow-root opens another directory, and only that one", "[sandbox]") {
    const fs::path root = make_tree("3"), base = root / "asset";
    Options options;
    options.allowed_roots = {root / "outside"};
    CHECK(code_of("../outside/secret.bin", base, options) == "ok");
    CHECK(code_of("link.bin", base, options) == "ok");
    CHECK(code_of("../../etc/passwd", base, options) == "UriEscapesRoot");
}

TEST_CASE("sandbox: load refuses an escaping buffer or image URI at its JSON pointer, reading nothing", "[sandbox]") {
    const fs::path root = make_tree("4"), base = root / "asset";
    auto j = test::quad_document();
    j["buffers"][0]["uri"] = "../outside/secret.bin";
    j["images"] = {{{"uri", "/etc/passwd"}}};
    test::write_text(base / "escape.gltf", j.dump());
    verve::diag::Reporter r;
    LoadFailure failure;
    CHECK_FALSE(load(base / "escape.gltf", r, failure));
    CHECK(failure.exit == verve::diag::ExitCode::InvalidInput);
    std::vector<std::string> found;
    for (const auto& d : r.diagnostics()) found.push_back(d.code + " " + d.pointer);
    CHECK(found == std::vector<std::string>{"UriEscapesRoot /buffers/0/uri", "UriAbsolute /images/0/uri"});
}

TEST_CASE("sandbox: tinygltf's fallback to the working directory reads nothing", "[sandbox]") {
    // tinygltf tries each URI against the asset's directory and then against ".": a file that
    // exists only in the working directory must not be found.
    const fs::path root = make_tree("5");
    auto j = test::quad_document();
    const auto bin = test::unbase64(j["buffers"][0]["uri"].get<std::string>().substr(37));
    test::write_bytes(fs::path(VERVE_BINARY_DIR) / "buildsys_cwd_only.bin", bin);
    j["buffers"][0]["uri"] = "buildsys_cwd_only.bin";
    test::write_text(root / "asset/cwd.gltf", j.dump());
    const fs::path cwd = fs::current_path();
    fs::current_path(VERVE_BINARY_DIR);
    verve::diag::Reporter r;
    LoadFailure failure;
    const auto doc = load(root / "asset/cwd.gltf", r, failure);
    fs::current_path(cwd);
    fs::remove(fs::path(VERVE_BINARY_DIR) / "buildsys_cwd_only.bin");
    CHECK_FALSE(doc);
}

TEST_CASE("sandbox: the files read are recorded, input first", "[sandbox]") {
    const fs::path sample = fs::path(VERVE_SOURCE_DIR) / "sample-inputs/mixed_materials.gltf";
    verve::diag::Reporter r;
    LoadFailure failure;
    const auto doc = load(sample, r, failure);
    REQUIRE(doc);
    REQUIRE(doc->files_read.size() == 6);
    CHECK(doc->files_read[0] == sample.string());
    std::vector<std::string> rest(doc->files_read.begin() + 1, doc->files_read.end());
    std::sort(rest.begin(), rest.end());
    const fs::path dir = sample.parent_path();
    CHECK(rest == std::vector<std::string>{
                      (dir / "mixed_materials.bin").string(), (dir / "textures/mixed_base.png").string(),
                      (dir / "textures/mixed_emissive.png").string(), (dir / "textures/mixed_mr.png").string(),
                      (dir / "textures/mixed_normal.png").string()});
    CHECK(decode_uri_like_tinygltf("a+b%41%2f") == "a bA/");
}
