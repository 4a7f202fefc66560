// Skins (skin.h): a small skinned scene of ours, baked by gl_asset_gen, against linear blend
// skinning computed here independently (row-major matrices, explicit inverses, no shared code).
#include <array>
#include <catch2/catch.hpp>
#include <cmath>

#include "compressed_compare.h"
#include "test_gltf.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/output/compile.h"
#include "verve/gl_asset_gen/scene/skin.h"

using namespace verve::gl_asset_gen;
using namespace verve::gl_asset_gen::test;
using nlohmann::json;

namespace {

using R4 = std::array<std::array<double, 4>, 4>;  // row-major

R4 eye() {
    R4 m{};
    for (int i = 0; i < 4; ++i) m[i][i] = 1;
    return m;
}
R4 mul(const R4& a, const R4& b) {
    R4 r{};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}
// T * R(q) * S, q = (x, y, z, w) unit.
R4 trs(std::array<double, 3> t, std::array<double, 4> q, std::array<double, 3> s) {
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    R4 m = eye();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m[i][j] = r[i][j] * s[j];
        m[i][3] = t[i];
    }
    return m;
}
std::array<double, 4> axis_angle(double ax, double ay, double az, double angle) {
    const double s = std::sin(angle / 2);
    return {ax * s, ay * s, az * s, std::cos(angle / 2)};
}
// Inverse of the upper 3x3 by Gauss-Jordan (independent of the cofactor form gl_asset_gen uses).
std::array<std::array<double, 3>, 3> inverse3(const R4& m) {
    double a[3][6];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 6; ++j) a[i][j] = j < 3 ? m[i][j] : (j - 3 == i ? 1 : 0);
    for (int c = 0; c < 3; ++c) {
        int p = c;
        for (int r = c + 1; r < 3; ++r)
            if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
        for (int j = 0; j < 6; ++j) std::swap(a[c][j], a[p][j]);
        const double d = a[c][c];
        for (int j = 0; j < 6; ++j) a[c][j] /= d;
        for (int r = 0; r < 3; ++r) {
            if (r == c) continue;
            const double f = a[r][c];
            for (int j = 0; j < 6; ++j) a[r][j] -= f * a[c][j];
        }
    }
    std::array<std::array<double, 3>, 3> inv{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) inv[i][j] = a[i][j + 3];
    return inv;
}

std::vector<float> column_major(const R4& m) {
    std::vector<float> out;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out.push_back(float(m[r][c]));
    return out;
}

// The scene: a 2 x 5 strip along +y (normals +z, tangents +x), joints 0 and 1 blended by height,
// a morph target pushing along +z. Joint nodes 1 (root) and 2 (its child); the mesh node 0 has a
// transform of its own, which skinning ignores.
struct Scene {
    json j;
    std::vector<float> pos, nrm, delta;
    std::vector<std::uint8_t> joints;
    std::vector<float> weights;
    std::vector<std::uint16_t> idx;
    R4 joint_world[2];
    R4 ibm[2];
};

Scene make_scene() {
    Scene s;
    const int rows = 5;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < 2; ++c) {
            const double y = 2.0 * r / (rows - 1);
            s.pos.insert(s.pos.end(), {float(c * 0.5 - 0.25), float(y), 0.1f * float(c)});
            s.nrm.insert(s.nrm.end(), {0, 0, 1});
            s.delta.insert(s.delta.end(), {0, 0, float(0.1 * y)});
            s.joints.insert(s.joints.end(), {0, 1, 0, 0});
            // Weights that do not sum to 1 on purpose on one vertex (skin.h: divided by their sum).
            const float w1 = float(y / 2);
            if (r == 2 && c == 1) {
                s.weights.insert(s.weights.end(), {0.25f, 0.25f, 0, 0});
            } else {
                s.weights.insert(s.weights.end(), {1 - w1, w1, 0, 0});
            }
        }
    for (int r = 0; r + 1 < rows; ++r) {
        const auto a = std::uint16_t(r * 2), b = std::uint16_t(a + 1), c = std::uint16_t(a + 2),
                   d = std::uint16_t(a + 3);
        s.idx.insert(s.idx.end(), {a, b, d, a, d, c});
    }
    const R4 root = trs({1, 0.5, 0}, axis_angle(0, 0, 1, 0.5), {1, 1, 1});
    const R4 child = trs({0, 1, 0}, axis_angle(1, 0, 0, 0.7), {1, 2, 0.5});
    s.joint_world[0] = root;
    s.joint_world[1] = mul(root, child);
    s.ibm[0] = eye();
    s.ibm[1] = trs({0, -1, 0}, {0, 0, 0, 1}, {1, 1, 1});
    std::vector<float> ibms = column_major(s.ibm[0]);
    const auto i1 = column_major(s.ibm[1]);
    ibms.insert(ibms.end(), i1.begin(), i1.end());

    Bin bin;
    const auto op = bin.append(s.pos), on = bin.append(s.nrm), oj = bin.append(s.joints), ow = bin.append(s.weights),
               oi = bin.append(s.idx), ob = bin.append(ibms), od = bin.append(s.delta);
    const std::size_t n = s.pos.size() / 3;
    json& j = s.j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", op}, {"byteLength", n * 12}},
                        {{"buffer", 0}, {"byteOffset", on}, {"byteLength", n * 12}},
                        {{"buffer", 0}, {"byteOffset", oj}, {"byteLength", n * 4}},
                        {{"buffer", 0}, {"byteOffset", ow}, {"byteLength", n * 16}},
                        {{"buffer", 0}, {"byteOffset", oi}, {"byteLength", s.idx.size() * 2}},
                        {{"buffer", 0}, {"byteOffset", ob}, {"byteLength", 128}},
                        {{"buffer", 0}, {"byteOffset", od}, {"byteLength", n * 12}}};
    json lo = {s.pos[0], s.pos[1], s.pos[2]}, hi = lo;
    for (std::size_t i = 0; i < s.pos.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3].get<float>(), s.pos[i]);
        hi[i % 3] = std::max(hi[i % 3].get<float>(), s.pos[i]);
    }
    j["accessors"] = {
        {{"bufferView", 0}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}, {"min", lo}, {"max", hi}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5121}, {"count", n}, {"type", "VEC4"}},
        {{"bufferView", 3}, {"componentType", 5126}, {"count", n}, {"type", "VEC4"}},
        {{"bufferView", 4}, {"componentType", 5123}, {"count", s.idx.size()}, {"type", "SCALAR"}},
        {{"bufferView", 5}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}},
        {{"bufferView", 6},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {0, 0, 0.2}}}};
    j["meshes"] = {{{"primitives",
                     {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"JOINTS_0", 2}, {"WEIGHTS_0", 3}}},
                       {"indices", 4},
                       {"targets", {{{"POSITION", 6}}}}}}},
                    {"name", "strip"}}};
    j["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", 5}}};
    j["nodes"] = {
        {{"mesh", 0}, {"skin", 0}, {"name", "skinned"}, {"translation", {100, 0, 0}}},
        {{"children", {2}}, {"translation", {1, 0.5, 0}}, {"rotation", {0, 0, std::sin(0.25), std::cos(0.25)}}},
        {{"translation", {0, 1, 0}}, {"rotation", {std::sin(0.35), 0, 0, std::cos(0.35)}}, {"scale", {1, 2, 0.5}}}};
    j["scenes"] = {{{"nodes", {0, 1}}}};
    j["scene"] = 0;
    return s;
}

// Linear blend skinning of vertex v, here: the blended matrix.
R4 blended(const Scene& s, std::size_t v) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) sum += s.weights[v * 4 + k];
    R4 m{};
    for (int k = 0; k < 4; ++k) {
        const double w = s.weights[v * 4 + k] / sum;
        if (w == 0) continue;
        const R4 jm = mul(s.joint_world[s.joints[v * 4 + k]], s.ibm[s.joints[v * 4 + k]]);
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m[r][c] += w * jm[r][c];
    }
    return m;
}

std::vector<Triangle> reference(const Scene& s) {
    std::vector<Triangle> out;
    for (std::size_t t = 0; t < s.idx.size(); t += 3) {
        Triangle tri;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t v = s.idx[t + k];
            const R4 m = blended(s, v);
            const auto inv = inverse3(m);
            double len = 0;
            for (int r = 0; r < 3; ++r) {
                tri[k].p[r] = m[r][3];
                for (int c = 0; c < 3; ++c) tri[k].p[r] += m[r][c] * s.pos[v * 3 + c];
                // inverse-transpose: row r of inv^T is column r of inv
                tri[k].n[r] = 0;
                for (int c = 0; c < 3; ++c) tri[k].n[r] += inv[c][r] * s.nrm[v * 3 + c];
                len += tri[k].n[r] * tri[k].n[r];
            }
            for (auto& x : tri[k].n) x /= std::sqrt(len);
        }
        out.push_back(tri);
    }
    return out;
}

bool has(const verve::diag::Reporter& r, const std::string& code, verve::diag::Severity sev,
         const std::string& pointer) {
    for (const auto& d : r.diagnostics())
        if (d.code == code && d.severity == sev && d.pointer == pointer) return true;
    return false;
}

}  // namespace

TEST_CASE("skin: a skinned strip bakes to independent linear blend skinning, node transform ignored", "[skin]") {
    const Scene s = make_scene();
    verve::diag::Reporter r;
    auto doc = load_json(s.j, r);
    INFO(all_diagnostics(r));
    REQUIRE(doc);
    const verve::vmesh::Mesh mesh = compile_unoptimized(*doc, r);
    CHECK(has(r, "SkinBaked", verve::diag::Severity::Warning, "/nodes/0/skin"));
    const auto got = triangles_of(mesh);
    const auto ref = reference(s);
    REQUIRE(got.size() == ref.size());
    const Match m = match_triangles(got, ref, 1e-5, 1e-5);
    INFO("max position error " << m.max_position_error << ", normal " << m.max_normal_error);
    CHECK(m.unmatched == 0);
    REQUIRE(mesh.nodes.size() == 1);
    CHECK(mesh.nodes[0].name == "skinned");
}

TEST_CASE("skin: morph deltas of a skinned mesh take the blended linear part", "[skin]") {
    const Scene s = make_scene();
    verve::diag::Reporter r;
    auto doc = load_json(s.j, r);
    INFO(all_diagnostics(r));
    REQUIRE(doc);
    auto baked = bake_skins(*doc, Options{}, r);
    REQUIRE(baked);
    const auto& nodes = baked->model.nodes;
    REQUIRE(nodes.size() == 4);
    CHECK(nodes[0].mesh == -1);
    CHECK(nodes[3].skin == -1);
    CHECK(nodes[3].translation.empty());
    const auto& prim = baked->model.meshes[static_cast<std::size_t>(nodes[3].mesh)].primitives[0];
    CHECK(prim.attributes.count("JOINTS_0") == 0);
    const auto d = read_accessor(*baked, prim.targets[0].at("POSITION"), "/t").value().values;
    for (std::size_t v = 0; v < s.pos.size() / 3; ++v) {
        const R4 m = blended(s, v);
        for (int row = 0; row < 3; ++row) {
            double e = 0;
            for (int col = 0; col < 3; ++col) e += m[row][col] * s.delta[v * 3 + col];
            CHECK(std::abs(d[v * 3 + row] - e) < 1e-6);
        }
    }
}

TEST_CASE("skin and animations: warnings, errors with --strict", "[skin]") {
    Scene s = make_scene();
    // Times 0, 0.1 (position floats 4 and 5), translations from the normals' view.
    s.j["accessors"].push_back({{"bufferView", 0},
                                {"byteOffset", 16},
                                {"componentType", 5126},
                                {"count", 2},
                                {"type", "SCALAR"},
                                {"min", {0}},
                                {"max", {0.1f}}});
    s.j["accessors"].push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
    s.j["animations"] = {{{"name", "wave"},
                          {"channels", {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "translation"}}}}}},
                          {"samplers", {{{"input", 7}, {"output", 8}}}}}};
    {
        verve::diag::Reporter r;
        auto doc = load_json(s.j, r);
        REQUIRE(doc);
        const bool ok = compile(*doc, Options{}, r).has_value();
        INFO(all_diagnostics(r));
        CHECK(ok);
        CHECK(has(r, "AnimationIgnored", verve::diag::Severity::Warning, "/animations/0"));
    }
    verve::diag::Reporter r;
    auto doc = load_json(s.j, r);
    INFO(all_diagnostics(r));
    REQUIRE(doc);
    Options strict;
    strict.strict = true;
    CHECK_FALSE(compile(*doc, strict, r));
    CHECK(has(r, "AnimationIgnored", verve::diag::Severity::Error, "/animations/0"));
}

TEST_CASE("skin: --strict makes a skinned mesh an error, and bad joints are errors at their accessor", "[skin]") {
    Scene s = make_scene();
    {
        verve::diag::Reporter r;
        auto doc = load_json(s.j, r);
        REQUIRE(doc);
        Options strict;
        strict.strict = true;
        CHECK_FALSE(compile(*doc, strict, r));
        INFO(all_diagnostics(r));
        // The scene's weights do not sum to 1 on purpose: --strict refuses that validator Error
        // first (compilation tolerates it otherwise), and the compiler's own findings wait for it.
        CHECK(has(r, "ACCESSOR_WEIGHTS_NON_NORMALIZED", verve::diag::Severity::Error,
                  "/meshes/0/primitives/0/attributes/WEIGHTS_0"));
    }
    {
        // The skin baking itself, on its own: with --strict a skinned node is an error.
        verve::diag::Reporter r;
        auto doc = load_json(s.j, r);
        REQUIRE(doc);
        Options strict;
        strict.strict = true;
        bake_skins(*doc, strict, r);
        CHECK(has(r, "SkinBaked", verve::diag::Severity::Error, "/nodes/0/skin"));
    }
    s.joints[13] = 7;  // vertex 3, second influence (weight 0.25)
    Bin bin;
    // Rebuild the buffer with the bad joint: the joints live at bufferView 2.
    const std::size_t off = s.j["bufferViews"][2]["byteOffset"];
    auto bytes = unbase64(s.j["buffers"][0]["uri"].get<std::string>().substr(37));
    bytes[off + 13] = 7;
    bin.bytes = bytes;
    s.j["buffers"][0]["uri"] = bin.uri();
    verve::diag::Reporter r;
    auto doc = load_json(s.j, r);
    INFO(all_diagnostics(r));
    REQUIRE(doc);
    CHECK_FALSE(compile(*doc, Options{}, r));
    // The validator's data pass finds it first, at the attribute that names the accessor (as
    // glTF-Validator reports it), so the baking never sees it.
    CHECK(has(r, "ACCESSOR_JOINTS_INDEX_OOB", verve::diag::Severity::Error,
              "/meshes/0/primitives/0/attributes/JOINTS_0"));
}
