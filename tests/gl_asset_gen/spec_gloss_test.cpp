// KHR_materials_pbrSpecularGlossiness input: the conversion to metallic-roughness against the
// spec-gloss shading it replaces (an independent GGX / Smith / Schlick evaluation of both models
// over a sweep of values and light-view pairs), the texel-by-texel textures, and the compiler's
// acceptance of the extension (KHR_texture_basisu still refused by name).
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "test_gltf.h"
#include "verve/gl_asset_gen/output/compile.h"
#include "verve/gl_asset_gen/textures/png_encode.h"
#include "verve/gl_asset_gen/textures/spec_gloss.h"
#include "verve/gl_asset_gen/textures/textures.h"

using namespace verve::gl_asset_gen;

namespace {

using Rgb = std::array<double, 3>;

// Radiance of one white directional light: (1 - F) c_diff / pi + D V F, times n.l (glTF 2.0
// Appendix B with the runtime's (1 - F) diffuse weight), alpha = roughness^2.
Rgb shade(const Rgb& c_diff, const Rgb& f0, double roughness, double nl, double nv, double nh, double vh) {
    const double a2 = std::max(roughness * roughness, 1e-3) * std::max(roughness * roughness, 1e-3);
    const double d = a2 / (M_PI * std::pow(nh * nh * (a2 - 1) + 1, 2));
    const double v = 0.5 / (nl * std::sqrt(nv * nv * (1 - a2) + a2) + nv * std::sqrt(nl * nl * (1 - a2) + a2));
    Rgb out{};
    for (std::size_t c = 0; c < 3; ++c) {
        const double f = f0[c] + (1 - f0[c]) * std::pow(1 - vh, 5);
        out[c] = ((1 - f) * c_diff[c] / M_PI + d * v * f) * nl;
    }
    return out;
}

// The largest radiance difference over light-view pairs (elevations 0..80 degrees, azimuths 0, 90,
// 180) relative to the largest spec-gloss radiance: one number per material.
double shading_error(const SpecGlossValue& sg, const MetalRoughValue& mr) {
    const double max_spec = std::max({sg.specular[0], sg.specular[1], sg.specular[2]});
    Rgb sg_diff{}, mr_diff{}, mr_f0{};
    for (std::size_t c = 0; c < 3; ++c) {
        sg_diff[c] = sg.diffuse[c] * (1 - max_spec);
        mr_diff[c] = mr.base[c] * (1 - mr.metallic);
        mr_f0[c] = 0.04 + (mr.base[c] - 0.04) * mr.metallic;
    }
    const Rgb sg_f0{sg.specular[0], sg.specular[1], sg.specular[2]};
    double peak = 1e-9, worst = 0;
    for (double el : {0.0, 30.0, 60.0, 80.0}) {
        for (double ev : {0.0, 30.0, 60.0, 80.0}) {
            for (double az : {0.0, 90.0, 180.0}) {
                const double tl = el * M_PI / 180, tv = ev * M_PI / 180, p = az * M_PI / 180;
                const double l[3] = {std::sin(tl), 0, std::cos(tl)};
                const double v[3] = {std::sin(tv) * std::cos(p), std::sin(tv) * std::sin(p), std::cos(tv)};
                double h[3] = {l[0] + v[0], l[1] + v[1], l[2] + v[2]};
                const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
                for (double& x : h) x /= hl;
                const double nh = h[2], vh = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
                const Rgb a = shade(sg_diff, sg_f0, 1 - sg.glossiness, l[2], v[2], nh, vh);
                const Rgb b = shade(mr_diff, mr_f0, mr.roughness, l[2], v[2], nh, vh);
                for (std::size_t c = 0; c < 3; ++c) {
                    peak = std::max(peak, a[c]);
                    worst = std::max(worst, std::abs(a[c] - b[c]));
                }
            }
        }
    }
    return worst / peak;
}

struct Stats {
    double max = 0, sum = 0;
    std::size_t n = 0;
    void add(double e) {
        max = std::max(max, e);
        sum += e;
        ++n;
    }
    double mean() const { return n ? sum / static_cast<double>(n) : 0; }
};

}  // namespace

TEST_CASE("spec-gloss to metallic-roughness: shading error over a sweep", "[spec_gloss]") {
    const double levels[] = {0.0, 0.02, 0.04, 0.1, 0.25, 0.5, 0.75, 1.0};
    // Families: 0 grey F0 = 0.04 (a dielectric), 1 grey F0 < 0.04, 2 grey F0 > 0.04 over black
    // diffuse (a metal), 3 other grey F0, 4 coloured F0; 5 all.
    const char* names[] = {"grey F0 0.04 (dielectric)", "grey F0 < 0.04", "grey F0 > 0.04, black diffuse (metal)",
                           "grey F0 > 0.04, other",     "coloured F0",    "all"};
    Stats ours[6], naive[6];
    for (double dr : levels) {
        for (double dg : {0.0, 0.5, 1.0}) {
            for (double s : levels) {
                for (double tint : {1.0, 0.5}) {  // 1: grey specular; 0.5: coloured (green halved)
                    for (double g : {0.0, 0.5, 0.9}) {
                        SpecGlossValue v;
                        v.diffuse = {dr, dg * dr, dr * 0.5, 1};
                        v.specular = {s, s * tint, s};
                        v.glossiness = g;
                        const MetalRoughValue mr = to_metal_rough(v);
                        REQUIRE(std::isfinite(mr.metallic));
                        // What a metallic-roughness renderer without KHR_materials_specular shows for
                        // glTF-Transform's metalRough() output: base = diffuse, metallic 0.
                        MetalRoughValue plain;
                        plain.base = v.diffuse;
                        plain.roughness = 1 - g;
                        const std::size_t family = tint != 1.0 ? 4 : s == 0.04 ? 0 : s < 0.04 ? 1 : dr == 0.0 ? 2 : 3;
                        for (std::size_t f : {family, std::size_t{5}}) {
                            ours[f].add(shading_error(v, mr));
                            naive[f].add(shading_error(v, plain));
                        }
                    }
                }
            }
        }
    }
    std::cout << "\nspec-gloss -> metal-rough: radiance error relative to the peak, max / mean over the materials "
                 "(48 light-view pairs each); ours | base = diffuse, metallic 0 (glTF-Transform's output "
                 "without KHR_materials_specular):\n";
    for (std::size_t f = 0; f < 6; ++f) {
        std::cout << "  " << names[f] << " (" << ours[f].n << "): " << ours[f].max << " / " << ours[f].mean() << " | "
                  << naive[f].max << " / " << naive[f].mean() << "\n";
    }
    // A dielectric with grey F0 0.04 and a pure metal are representable exactly.
    CHECK(ours[0].max < 1e-6);
    CHECK(ours[2].max < 1e-6);
    CHECK(ours[5].mean() < naive[5].mean());
}

TEST_CASE("spec-gloss to metallic-roughness: exact values", "[spec_gloss]") {
    // A metal: black diffuse, specular = its colour, metallic 1.
    SpecGlossValue gold;
    gold.diffuse = {0, 0, 0, 0.5};
    gold.specular = {1.0, 0.78, 0.34};
    gold.glossiness = 0.8;
    const auto g = to_metal_rough(gold);
    CHECK(g.metallic == Approx(1.0).margin(1e-9));
    CHECK(g.base[1] == Approx(0.78).margin(1e-6));
    CHECK(g.base[3] == 0.5);
    CHECK(g.roughness == Approx(0.2));
    // A dielectric with F0 0.04: metallic 0, base = diffuse * 0.96 (c_diff preserved exactly).
    SpecGlossValue plastic;
    plastic.diffuse = {0.5, 0.25, 0.1, 1};
    plastic.specular = {0.04, 0.04, 0.04};
    const auto p = to_metal_rough(plastic);
    CHECK(p.metallic == Approx(0.0).margin(1e-9));
    CHECK(p.base[0] == Approx(0.48));
    // Out-of-range and non-finite input stays finite and in range.
    SpecGlossValue wild;
    wild.diffuse = {NAN, 2, -1, 1};
    wild.specular = {INFINITY, 0.5, 0.5};
    const auto w = to_metal_rough(wild);
    for (double c : w.base) CHECK((c >= 0 && c <= 1));
    CHECK((w.metallic >= 0 && w.metallic <= 1));
}

namespace {

nlohmann::json spec_gloss_document(const nlohmann::json& ext) {
    auto j = test::quad_document({}, 0);
    j["extensionsUsed"] = {"KHR_materials_pbrSpecularGlossiness"};
    j["extensionsRequired"] = {"KHR_materials_pbrSpecularGlossiness"};
    j["materials"] = {{{"extensions", {{"KHR_materials_pbrSpecularGlossiness", ext}}}}};
    return j;
}

std::string png_uri(const std::vector<std::uint8_t>& rgba, std::uint32_t w, std::uint32_t h) {
    return "data:image/png;base64," + test::base64(encode_png_rgba8(rgba, w, h));
}

}  // namespace

TEST_CASE("spec-gloss factors compile to the converted metallic-roughness material", "[spec_gloss]") {
    const auto j = spec_gloss_document(
        {{"diffuseFactor", {0.6, 0.3, 0.2, 0.9}}, {"specularFactor", {0.5, 0.5, 0.5}}, {"glossinessFactor", 0.7}});
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    auto compiled = compile(*doc, Options{}, r);
    INFO((r.diagnostics().empty() ? std::string() : r.diagnostics()[0].message));
    REQUIRE(compiled);
    REQUIRE(compiled->mesh.materials.size() == 1);
    const auto& m = compiled->mesh.materials[0];
    SpecGlossValue v;
    v.diffuse = {0.6, 0.3, 0.2, 0.9};
    v.specular = {0.5, 0.5, 0.5};
    v.glossiness = 0.7;
    const auto want = to_metal_rough(v);
    CHECK(m.metallic_factor == Approx(want.metallic));
    CHECK(m.roughness_factor == Approx(0.3));
    CHECK(m.base_color_factor[0] == Approx(want.base[0]));
    CHECK(m.base_color_factor[3] == Approx(0.9));
    CHECK(want.metallic > 0.3);  // a half-bright grey specular is mostly metal
}

TEST_CASE("spec-gloss textures are converted texel by texel", "[spec_gloss]") {
    // 2x2 diffuse (sRGB) and spec-gloss (sRGB specular, linear gloss) textures.
    const std::vector<std::uint8_t> diffuse{200, 100, 50, 255, 0, 0, 0, 255, 255, 255, 255, 128, 30, 60, 90, 255};
    const std::vector<std::uint8_t> sg{10, 10, 10, 255, 255, 200, 80, 128, 50, 50, 50, 0, 128, 128, 128, 64};
    auto j = spec_gloss_document(
        {{"diffuseTexture", {{"index", 0}}}, {"specularGlossinessTexture", {{"index", 1}}}, {"glossinessFactor", 0.5}});
    j["images"] = {{{"uri", png_uri(diffuse, 2, 2)}}, {{"uri", png_uri(sg, 2, 2)}}};
    j["textures"] = {{{"source", 0}}, {{"source", 1}}};
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    auto converted = convert_spec_gloss(*doc, r);
    REQUIRE(converted);
    const auto& pbr = converted->model.materials[0].pbrMetallicRoughness;
    REQUIRE(pbr.baseColorTexture.index == 2);
    REQUIRE(pbr.metallicRoughnessTexture.index == 3);
    CHECK(converted->model.materials[0].extensions.count("KHR_materials_pbrSpecularGlossiness") == 0);
    auto base = decode_image(converted->image_bytes[2], "t", "");
    auto mr = decode_image(converted->image_bytes[3], "t", "");
    REQUIRE(base);
    REQUIRE(mr);
    REQUIRE(base->width == 2);
    // 8-bit PNGs decode as stored (Image::rgba8); the checks read them as values in [0, 1].
    auto value = [](const Image& im, std::size_t i) { return im.rgba8[i] / 255.0; };
    REQUIRE(base->rgba8.size() == 16);
    REQUIRE(mr->rgba8.size() == 16);
    auto lin = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
    auto enc = [](double c) { return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1 / 2.4) - 0.055; };
    double worst = 0;
    for (std::size_t t = 0; t < 4; ++t) {
        INFO("texel " << t);
        SpecGlossValue v;
        for (std::size_t c = 0; c < 3; ++c) {
            v.diffuse[c] = lin(diffuse[t * 4 + c] / 255.0);
            v.specular[c] = lin(sg[t * 4 + c] / 255.0);
        }
        v.diffuse[3] = diffuse[t * 4 + 3] / 255.0;
        v.glossiness = 0.5 * sg[t * 4 + 3] / 255.0;
        const auto want = to_metal_rough(v);
        for (std::size_t c = 0; c < 3; ++c)
            CHECK(value(*base, t * 4 + c) == Approx(enc(want.base[c])).margin(0.6 / 255));
        CHECK(value(*base, t * 4 + 3) == Approx(want.base[3]).margin(0.6 / 255));
        CHECK(value(*mr, t * 4 + 1) == Approx(want.roughness).margin(0.6 / 255));
        CHECK(value(*mr, t * 4 + 2) == Approx(want.metallic).margin(0.6 / 255));
        for (std::size_t c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(value(*base, t * 4 + c) - enc(want.base[c])));
        worst = std::max(worst, std::abs(value(*mr, t * 4 + 2) - want.metallic));
    }
    std::cout << "spec-gloss texels: worst stored value against the per-texel conversion " << worst * 255
              << " / 255 (8-bit rounding)\n";
    // And the whole asset compiles, with the two converted textures.
    auto compiled = compile(*doc, Options{}, r);
    REQUIRE(compiled);
    CHECK(compiled->mesh.textures.size() == 2);
}

TEST_CASE("a dielectric diffuse texture keeps its image", "[spec_gloss]") {
    auto j = spec_gloss_document({{"diffuseTexture", {{"index", 0}}}, {"specularFactor", {0.04, 0.04, 0.04}}});
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    REQUIRE(doc);
    auto converted = convert_spec_gloss(*doc, r);
    REQUIRE(converted);
    CHECK(converted->model.images.size() == 1);
    const auto& pbr = converted->model.materials[0].pbrMetallicRoughness;
    CHECK(pbr.baseColorTexture.index == 0);
    CHECK(pbr.metallicFactor == 0);
    CHECK(pbr.baseColorFactor[0] == Approx(0.96));
}

TEST_CASE("required extensions gl_asset_gen does not compile are refused by name", "[spec_gloss]") {
    auto j = test::quad_document();
    j["extensionsUsed"] = {"KHR_texture_basisu"};
    j["extensionsRequired"] = {"KHR_texture_basisu"};
    verve::diag::Reporter r;
    CHECK_FALSE(test::load_json(j, r));
    bool named = false;
    for (const auto& d : r.diagnostics()) {
        named = named || (d.code == "UNSUPPORTED_EXTENSION" && d.pointer == "/extensionsRequired/0" &&
                          d.message.find("KHR_texture_basisu") != std::string::npos);
    }
    CHECK(named);
}
