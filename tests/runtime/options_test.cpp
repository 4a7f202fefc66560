// Command-line values: strict parsing, rejected (never clamped) when invalid.
#include <catch2/catch.hpp>

#include <cmath>

#include "verve/runtime/fog.h"
#include "verve/runtime/lights.h"
#include "verve/runtime/preview.h"

using namespace verve::runtime;

TEST_CASE("lights parse and reject bad values", "[options]") {
    auto d = parse_light("dir:0,-2,0,3");
    REQUIRE(d.ok());
    CHECK(d->kind == LightKind::Directional);
    CHECK(d->direction.y == Approx(-1));
    CHECK(d->intensity == 3);
    auto s = parse_light("spot:0,3,0,0,-1,0,10,15,25,8@1,0.5,0.25");
    REQUIRE(s.ok());
    CHECK(s->kind == LightKind::Spot);
    CHECK(s->range == 8);
    CHECK(s->color.y == 0.5f);
    auto r = parse_light("rect:0,2,0,0.5,0,0,0,0,0.5,4");
    REQUIRE(r.ok());
    CHECK(r->kind == LightKind::Rect);
    CHECK(parse_light("point:1,2,3,4").ok());
    for (const char* bad :
         {"dir:0,0,0,1", "dir:0,-1,0", "sun:0,-1,0,1", "point:1,2,3,-4", "point:1,2,x,4", "spot:0,3,0,0,-1,0,10,30,20",
          "rect:0,0,0,1,0,0,2,0,0,1", "dir:0,-1,0,1@1,1", "dir:0,-1,0,nan", "point:1,,3,4", "dir"}) {
        auto e = parse_light(bad);
        CHECK_FALSE(e.ok());
        if (!e.ok()) CHECK(e.error().code == "BadOption");
    }
}

TEST_CASE("camera, size, pixel and weights parse strictly", "[options]") {
    auto a = parse_camera("auto");
    REQUIRE(a.ok());
    CHECK_FALSE(a->has_value());
    auto c = parse_camera("45,-30,5");
    REQUIRE(c.ok());
    REQUIRE(c->has_value());
    CHECK((*c)->distance == 5);
    CHECK_FALSE(parse_camera("45,-30,0").ok());
    CHECK_FALSE(parse_camera("45,-95,3").ok());
    CHECK_FALSE(parse_camera("45,-30").ok());
    auto sz = parse_size("640x480");
    REQUIRE(sz.ok());
    CHECK(sz->first == 640);
    CHECK(sz->second == 480);
    CHECK_FALSE(parse_size("0x10").ok());
    CHECK_FALSE(parse_size("10x99999").ok());
    CHECK_FALSE(parse_size("10X10").ok());
    CHECK_FALSE(parse_size("10x-1").ok());
    CHECK(parse_pixel("3,4").ok());
    CHECK_FALSE(parse_pixel("3;4").ok());
    auto w = parse_floats("0,1,0.5");
    REQUIRE(w.ok());
    CHECK(w->size() == 3);
    CHECK_FALSE(parse_floats("").ok());
    CHECK_FALSE(parse_floats("1,inf").ok());
}

TEST_CASE("fog parses the seed's seven scalars strictly and follows its formulas, and the debug views parse",
          "[options][fog]") {
    auto l = parse_fog("linear,0.5,0.6,0.7,2,10,0");
    REQUIRE(l.ok());
    CHECK(l->mode == FogMode::Linear);
    CHECK(l->color.y == 0.6f);
    CHECK(l->near == 2);
    CHECK(l->far == 10);
    auto e = parse_fog("2,0.5,0.5,0.5,0,0,0.3");  // data-glfog numbers its modes
    REQUIRE(e.ok());
    CHECK(e->mode == FogMode::Exp);
    CHECK(e->density == 0.3f);
    CHECK(parse_fog("exp2,0,0,0,0,0,1")->mode == FogMode::Exp2);
    CHECK(parse_fog("none")->mode == FogMode::None);
    for (const char* bad : {"linear,0.5,0.5,0.5,10,2,0", "linear,0.5,0.5,0.5,-1,2,0", "exp,0.5,0.5,0.5,0,0,-1",
                            "fogg,0.5,0.5,0.5,0,1,0", "4,0.5,0.5,0.5,0,1,0", "linear,0.5,0.5,0.5,0,1",
                            "linear,-0.5,0.5,0.5,0,1,0", "exp,0.5,0.5,0.5,0,0,nan", "linear", ""}) {
        INFO(bad);
        auto f = parse_fog(bad);
        CHECK_FALSE(f.ok());
        if (!f.ok()) CHECK(f.error().code == "BadOption");
    }
    // The fractions follow the seed's formulas, stable at the extremes.
    Fog f;
    f.mode = FogMode::Linear;
    f.near = 2;
    f.far = 10;
    CHECK(fog_fraction(f, 0) == 0);
    CHECK(fog_fraction(f, 6) == Approx(0.5));
    CHECK(fog_fraction(f, 1e30f) == 1);
    f.mode = FogMode::Exp;
    f.density = 0.5f;
    CHECK(fog_fraction(f, 2) == Approx(1 - std::exp(-1.0)));
    CHECK(fog_fraction(f, 1e30f) == 1);
    f.mode = FogMode::Exp2;
    CHECK(fog_fraction(f, 2) == Approx(1 - std::exp(-1.0)));
    CHECK(fog_fraction(f, 4) == Approx(1 - std::exp(-4.0)));
    f.density = 0;
    CHECK(fog_fraction(f, 1e30f) == 0);
    f.mode = FogMode::None;
    CHECK(fog_fraction(f, 5) == 0);
    // --debug names a prepass target.
    CHECK(*parse_debug_view("depth") == DebugView::Depth);
    CHECK(*parse_debug_view("normals") == DebugView::Normals);
    CHECK(*parse_debug_view("none") == DebugView::None);
    CHECK_FALSE(parse_debug_view("normal").ok());
}
