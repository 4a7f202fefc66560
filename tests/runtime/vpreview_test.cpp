// vpreview end to end: exit codes, --stream, --pick, --turntable, --morph, the LTC rule.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "damaged_container.h"
#include "process.h"
#include "scratch_dir.h"
#include "test_scenes.h"
#include "verve/formats/file_io.h"
#include "verve/formats/ltc.h"
#include "verve/runtime/image.h"

namespace fs = std::filesystem;
using namespace verve;

namespace {

struct Run {
    int rc = -1;
    std::string out;
};

const fs::path& dir() {
    static const fs::path d = verve::test_support::scratch_dir("runtime_vpreview_test");
    return d;
}

fs::path write_mesh(const std::string& name, const vmesh::Mesh& mesh) {
    const fs::path p = dir() / (name + ".vmesh");
    auto bytes = vmesh::write(mesh);
    REQUIRE(bytes.ok());
    REQUIRE(fmt::write_file_atomic(p, *bytes).ok());
    return p;
}

Run vpreview(const std::string& args, const std::string& env = "") {
    Run r;
    r.rc = verve::test_support::shell(
        (env.empty() ? std::string() : env + " ") + verve::test_support::command(VPREVIEW_EXE, args), &r.out);
    return r;
}

}  // namespace

TEST_CASE("vpreview --stream prints the stream of the mixed-materials pair", "[vpreview]") {
    const fs::path m = write_mesh("mixed", runtime::test::mixed_materials());
    const Run r = vpreview("\"" + m.string() + "\" --stream --size 64x64");
    INFO(r.out);
    REQUIRE(r.rc == 0);
    std::size_t pipelines = 0;
    for (std::size_t at = r.out.find("SET_PIPELINE"); at != std::string::npos; at = r.out.find("SET_PIPELINE", at + 1))
        ++pipelines;
    CHECK(pipelines == 2);
    CHECK(r.out.find("DRAW_PBR node=1 name=\"BaseOnly\"") != std::string::npos);
    // Repeated --light options, one value each, before the model.
    const Run l = vpreview("--light dir:0,-1,0,2 --light point:0,2,0,3 \"" + m.string() + "\" --stream");
    REQUIRE(l.rc == 0);
    CHECK(l.out.find("SET_LIGHTS count=2 kinds=directional,point shadow=1 area=0") != std::string::npos);
    const Run none = vpreview("--light none \"" + m.string() + "\" --stream");
    REQUIRE(none.rc == 0);
    CHECK(none.out.find("SET_LIGHTS count=0 kinds=none shadow=0 area=0") != std::string::npos);
}

TEST_CASE("vpreview writes a PNG, a turntable sheet and picks nodes", "[vpreview]") {
    const fs::path m = write_mesh("floor", runtime::test::cube_on_floor());
    const fs::path png = dir() / "floor.png", sheet = dir() / "sheet.png";
    Run r = vpreview("\"" + m.string() + "\" --size 64x48 -o \"" + png.string() + "\"");
    INFO(r.out);
    REQUIRE(r.rc == 0);
    auto img = runtime::read_png(png);
    REQUIRE(img.ok());
    CHECK(img->width == 64);
    CHECK(img->height == 48);
    r = vpreview("\"" + m.string() + "\" --size 32x32 --turntable 4 -o \"" + sheet.string() + "\"");
    REQUIRE(r.rc == 0);
    auto s = runtime::read_png(sheet);
    REQUIRE(s.ok());
    CHECK(s->width == 64);
    CHECK(s->height == 64);
    // A sheet over the PNG writer's 16384 a side is refused before any frame, by both backends
    // (the WebGL2 one before it starts the browser).
    for (const char* backend : {"egl", "webgl2"}) {
        INFO(backend);
        r = vpreview("\"" + m.string() + "\" --backend " + backend + " --size 8192x8192 --turntable 5 -o \"" +
                     (dir() / "huge.png").string() + "\"");
        CHECK(r.rc == 2);
        CHECK(r.out.find("error[BadOption]: --turntable 5 at 8192x8192 makes a 24576x16384 contact sheet") !=
              std::string::npos);
        CHECK_FALSE(fs::exists(dir() / "huge.png"));
    }
    // The auto camera frames the scene: the centre pixel is the cube, a corner is background.
    r = vpreview("\"" + m.string() + "\" --size 64x64 --pick 32,30");
    REQUIRE(r.rc == 0);
    CHECK(r.out.find("\"Cube\"") != std::string::npos);
    r = vpreview("\"" + m.string() + "\" --size 64x64 --pick 0,0");
    REQUIRE(r.rc == 0);
    CHECK(r.out.find("none") != std::string::npos);
}

TEST_CASE("vpreview exit codes: command line 2, invalid input 1, I/O 3", "[vpreview]") {
    const fs::path m = write_mesh("floor2", runtime::test::cube_on_floor());
    const std::string q = "\"" + m.string() + "\"";
    CHECK(vpreview(q + " --size 0x10 --stream").rc == 2);
    CHECK(vpreview(q + " --camera 1,2 --stream").rc == 2);
    CHECK(vpreview(q + " --light sun:1,2,3 --stream").rc == 2);
    CHECK(vpreview(q + " --pick 999,0").rc == 2);
    CHECK(vpreview(q + " --morph 1 --stream").rc == 2);  // the mesh has no morph targets
    CHECK(vpreview(q).rc == 2);                          // nothing to do
    // A rect light needs --ltc; the tables are not read otherwise (a bogus path is fine).
    CHECK(vpreview(q + " --light rect:0,2,0,0.5,0,0,0,0,0.5,4 --stream").rc == 2);
    CHECK(vpreview(q + " --ltc /nonexistent/ltc.bin --stream").rc == 0);
    CHECK(vpreview(q + " --ltc /nonexistent/ltc.bin --light rect:0,2,0,0.5,0,0,0,0,0.5,4 --stream").rc == 3);
    CHECK(vpreview("/nonexistent/model.vmesh --stream").rc == 3);
    CHECK(vpreview(q + " --env " + q + " --stream").rc == 1);  // a vmesh is not a venv
    const fs::path bad = dir() / "bad.vmesh";
    {
        std::ofstream f(bad, std::ios::binary);
        f << "not a vmesh";
    }
    CHECK(vpreview("\"" + bad.string() + "\" --stream").rc == 1);
}

TEST_CASE("vpreview reports a damaged ltc.bin with the format's code and byte offset", "[vpreview]") {
    const fs::path m = write_mesh("floor_ltc", runtime::test::cube_on_floor());
    auto bytes = ltc::write(runtime::test::cosine_ltc());
    REQUIRE(bytes.ok());
    for (const auto& damaged : test_support::damaged_copies(*bytes, "ltc")) {
        // The reader's own error, printed as vinspect prints it, is the reference.
        const auto expected = ltc::read(damaged.bytes);
        REQUIRE_FALSE(expected.ok());
        CHECK(expected.error().code == damaged.code);
        const fs::path file = dir() / damaged.name;
        REQUIRE(fmt::write_file_atomic(file, damaged.bytes).ok());
        const Run r = vpreview("\"" + m.string() + "\" --ltc \"" + file.string() +
                               "\" --light rect:0,2,0,0.5,0,0,0,0,0.5,4 --stream");
        CHECK(r.rc == 1);
        CHECK(r.out == diag::format(diag::from_format_error(expected.error(), file.string())) + "\n");
    }
}

TEST_CASE("vpreview --morph changes the picture of the morph cube", "[vpreview][morph]") {
    const fs::path m = write_mesh("morph", runtime::test::morph_cube());
    const fs::path a = dir() / "m0.png", b = dir() / "m1.png";
    REQUIRE(vpreview("\"" + m.string() + "\" --size 48x48 --camera 30,-20,4 --morph 0 -o \"" + a.string() + "\"").rc ==
            0);
    REQUIRE(vpreview("\"" + m.string() + "\" --size 48x48 --camera 30,-20,4 --morph 1 -o \"" + b.string() + "\"").rc ==
            0);
    auto i0 = runtime::read_png(a), i1 = runtime::read_png(b);
    REQUIRE(i0.ok());
    REQUIRE(i1.ok());
    CHECK(runtime::differing_pixels(*i0, *i1) > 50);
}

TEST_CASE("vpreview --morph NAME=W addresses a target by name or index", "[vpreview][morph]") {
    const fs::path m = write_mesh("morph_named", runtime::test::morph_cube());
    const fs::path a = dir() / "mn_index.png", b = dir() / "mn_name.png", c = dir() / "mn_pos.png";
    const std::string base = "\"" + m.string() + "\" --size 48x48 --camera 30,-20,4 ";
    REQUIRE(vpreview(base + "--morph lift=1 -o \"" + b.string() + "\"").rc == 0);
    REQUIRE(vpreview(base + "--morph 0=1 -o \"" + a.string() + "\"").rc == 0);
    REQUIRE(vpreview(base + "--morph 1 -o \"" + c.string() + "\"").rc == 0);
    auto ia = runtime::read_png(a), ib = runtime::read_png(b), ic = runtime::read_png(c);
    REQUIRE(ia.ok());
    REQUIRE(ib.ok());
    REQUIRE(ic.ok());
    CHECK(ia->rgba == ic->rgba);
    CHECK(ib->rgba == ic->rgba);
    CHECK(vpreview(base + "--morph frown=1 --stream").rc == 2);
    CHECK(vpreview(base + "--morph lift= --stream").rc == 2);
}

TEST_CASE("vpreview writes the same image whatever llvmpipe's thread count", "[vpreview]") {
    const fs::path m = write_mesh("threads", runtime::test::mixed_materials());
    const fs::path a = dir() / "t1.png", b = dir() / "t4.png";
    REQUIRE(vpreview("\"" + m.string() + "\" --size 64x64 -o \"" + a.string() + "\"", "LP_NUM_THREADS=1").rc == 0);
    REQUIRE(vpreview("\"" + m.string() + "\" --size 64x64 -o \"" + b.string() + "\"", "LP_NUM_THREADS=4").rc == 0);
    auto i1 = runtime::read_png(a), i4 = runtime::read_png(b);
    REQUIRE(i1.ok());
    REQUIRE(i4.ok());
    CHECK(i1->rgba == i4->rgba);
}

TEST_CASE("vpreview --camera close to a small cube in a huge scene keeps the cube", "[vpreview][camera]") {
    // A unit cube at the origin, cubes at +-1000 on each axis: the clip planes once followed the
    // scene's radius (near = 17 units) and culled everything.
    const fs::path m = write_mesh("far_cubes", runtime::test::far_cubes());
    const Run r = vpreview("\"" + m.string() + "\" --size 64x64 --camera 30,-20,3 --pick 32,32 --stream");
    INFO(r.out);
    REQUIRE(r.rc == 0);
    CHECK(r.out.find("DRAW_PBR node=0 name=\"Small\"") != std::string::npos);
    CHECK(r.out.find("pick 32,32: node 0 \"Small\"") != std::string::npos);
}

TEST_CASE("vpreview: lights marked shadow print SHADOW_PASS lines first, and --fog with --debug run",
          "[vpreview][shadow]") {
    const fs::path m = write_mesh("shadow_lights", runtime::test::cube_on_floor());
    const std::string q = "\"" + m.string() + "\"";
    const Run r =
        vpreview(q + " --size 64x64 --stream --light point:0,2.5,1,6,shadow --light spot:-2,3,0,1,-1,0,8,20,30");
    INFO(r.out);
    REQUIRE(r.rc == 0);
    // Only the marked point light casts (the spot would by default): six faces, then the stream.
    CHECK(r.out.rfind("SHADOW_PASS light=0 kind=point face=+x tile=0 culled=", 0) == 0);
    CHECK(r.out.find("kind=spot") == std::string::npos);
    CHECK(r.out.find("SET_LIGHTS count=2 kinds=point,spot shadow=1 area=0") != std::string::npos);
    // --fog's values reach the renderer (fog itself: shadow_render_test.cpp); --debug writes the prepass.
    const fs::path depth = dir() / "depth.png";
    CHECK(vpreview(q + " --size 32x32 --fog exp2,0.5,0.5,0.5,0,0,0.2 --debug depth -o \"" + depth.string() + "\"").rc ==
          0);
    auto d = runtime::read_png(depth);
    REQUIRE(d.ok());
    CHECK(d->pixel(0, 0)[0] == 255);  // the background is at the far plane
    CHECK(vpreview(q + " --fog exp2,0.5,0.5,0.5,0,0,-1 --stream").rc == 2);
}
