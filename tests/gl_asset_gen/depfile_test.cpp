// Depfiles (depfile.h): GCC-style escaping that Make and Ninja both read back.
#include <catch2/catch.hpp>

#include "buildsys_support.h"
#include "verve/gl_asset_gen/output/depfile.h"

using namespace verve::gl_asset_gen;

TEST_CASE("depfile: spaces, '#', ':' and '$' are escaped, unrepresentable names refused", "[depfile]") {
    CHECK(*depfile_escape("plain/path-1_2.bin") == "plain/path-1_2.bin");
    CHECK(*depfile_escape("my dir/a b.bin") == "my\\ dir/a\\ b.bin");
    CHECK(*depfile_escape("#1:$x") == "\\#1\\:$$x");
    for (const char* bad : {"a\nb", "a\\b", "a\tb", "a\rb"}) {
        const auto e = depfile_escape(bad);
        REQUIRE_FALSE(e);
        CHECK(e.error().code == "DepfileUnrepresentable");
    }
}

TEST_CASE("depfile: one rule, each dependency once, in order", "[depfile]") {
    const auto text = depfile_text("out/a.vmesh", {"a.gltf", "a.bin", "a.gltf", "tex/b c.png"});
    REQUIRE(text);
    CHECK(*text == "out/a.vmesh: \\\n  a.gltf \\\n  a.bin \\\n  tex/b\\ c.png\n");
}

TEST_CASE("depfile: written atomically, readable by make", "[depfile]") {
    if (test::shell("command -v make") != 0) {
        WARN("SKIPPED: make is not installed (Debian package 'make')");
        return;
    }
    const auto dir = test::fresh_dir("depfile_make");
    test::write_text(dir / "in put#1.bin", "x");
    test::write_text(dir / "out.vmesh", "x");
    REQUIRE(write_depfile(dir / "out.d", "out.vmesh", {"in put#1.bin"}));
    // Make reads the rule: the output is up to date, then out of date once the input is newer.
    test::write_text(dir / "Makefile", "out.vmesh:\n\ttouch out.vmesh\n-include out.d\n");
    std::string out;
    CHECK(test::shell("touch -d '2000-01-01' " + test::quote("in put#1.bin") + " && make -q out.vmesh", &out, dir) ==
          0);
    CHECK(test::shell("touch " + test::quote("in put#1.bin") + " && make -q out.vmesh", &out, dir) == 1);
    std::size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.path().filename() == "out.d" ? 1 : 0;
    CHECK(entries == 1);
}
