#include "test_scenes.h"

#include <cmath>
#include <numbers>

#include "verve/formats/half.h"

namespace verve::runtime::test {

namespace {

using namespace vmesh;

constexpr int kPos = static_cast<int>(Attribute::Position);
constexpr int kNrm = static_cast<int>(Attribute::Normal);
constexpr int kTan = static_cast<int>(Attribute::Tangent);
constexpr int kUv0 = static_cast<int>(Attribute::Uv0);

// An axis-aligned box from lo to hi: 24 vertices (4 per face), counter-clockwise outside.
Submesh box(std::array<float, 3> lo, std::array<float, 3> hi, bool tangents) {
    Submesh s;
    const float faces[6][4][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}, {1, 1, 1}},  // +x: normal, u axis, v axis (unused last)
        {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 1}},  {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {1, 1, 1}},
        {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {1, 1, 1}},  {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}},
        {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {1, 1, 1}},
    };
    const float c[3] = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    const float h[3] = {(hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, (hi[2] - lo[2]) / 2};
    for (int f = 0; f < 6; ++f) {
        const auto& n = faces[f][0];
        const auto& u = faces[f][1];
        const auto& v = faces[f][2];
        const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        const auto base = static_cast<std::uint32_t>(f * 4);
        for (const auto& k : corners) {
            for (int a = 0; a < 3; ++a) s.attributes[kPos].push_back(c[a] + h[a] * (n[a] + k[0] * u[a] + k[1] * v[a]));
            for (int a = 0; a < 3; ++a) s.attributes[kNrm].push_back(n[a]);
            s.attributes[kUv0].push_back((k[0] + 1) / 2);
            s.attributes[kUv0].push_back((1 - k[1]) / 2);
            if (tangents) {
                for (int a = 0; a < 3; ++a) s.attributes[kTan].push_back(u[a]);
                s.attributes[kTan].push_back(1);
            }
        }
        s.indices.insert(s.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    s.vertex_count = 24;
    return s;
}

Submesh sphere(std::array<float, 3> centre, float radius, int rings, int segments) {
    Submesh s;
    for (int r = 0; r <= rings; ++r) {
        const float theta = std::numbers::pi_v<float> * static_cast<float>(r) / static_cast<float>(rings);
        for (int g = 0; g <= segments; ++g) {
            const float phi = 2 * std::numbers::pi_v<float> * static_cast<float>(g) / static_cast<float>(segments);
            const float n[3] = {std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
            for (int a = 0; a < 3; ++a) {
                s.attributes[kPos].push_back(centre[static_cast<std::size_t>(a)] + radius * n[a]);
                s.attributes[kNrm].push_back(n[a]);
            }
        }
    }
    const auto row = static_cast<std::uint32_t>(segments + 1);
    for (std::uint32_t r = 0; r < static_cast<std::uint32_t>(rings); ++r)
        for (std::uint32_t g = 0; g < static_cast<std::uint32_t>(segments); ++g) {
            const std::uint32_t a = r * row + g, b = a + row;
            s.indices.insert(s.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    s.vertex_count = static_cast<std::uint32_t>((rings + 1) * (segments + 1));
    return s;
}

Texture checker(bool srgb, std::array<std::uint8_t, 4> a, std::array<std::uint8_t, 4> b) {
    Texture t;
    t.width = t.height = 8;
    t.srgb = srgb;
    for (std::uint32_t l = 0; l < 4; ++l) {
        const std::uint32_t s = 8u >> l;
        std::vector<std::uint8_t> level;
        for (std::uint32_t y = 0; y < s; ++y)
            for (std::uint32_t x = 0; x < s; ++x) {
                const auto& c = (((x >> (2 - std::min(l, 2u))) + (y >> (2 - std::min(l, 2u)))) & 1) ? a : b;
                level.insert(level.end(), c.begin(), c.end());
            }
        t.mips.push_back(std::move(level));
    }
    return t;
}

Node node_for(const Mesh& m, std::string name, std::uint32_t first, std::uint32_t count) {
    Node n;
    n.name = std::move(name);
    n.first_submesh = first;
    n.submesh_count = count;
    n.aabb_min = {1e30f, 1e30f, 1e30f};
    n.aabb_max = {-1e30f, -1e30f, -1e30f};
    for (std::uint32_t s = first; s < first + count; ++s) {
        const auto& p = m.submeshes[s].attributes[kPos];
        for (std::size_t i = 0; i < p.size(); ++i) {
            n.aabb_min[i % 3] = std::min(n.aabb_min[i % 3], p[i]);
            n.aabb_max[i % 3] = std::max(n.aabb_max[i % 3], p[i]);
        }
    }
    return n;
}

void finish(Mesh& m) {
    m.provenance = {"runtime-tests", "0.1.0", 0};
    for (Submesh& s : m.submeshes) s.variant_bits = derive_variant(m, s);
}

// A material of constant factors (its other fields at their defaults).
Material factors(std::array<float, 4> base_color, float metallic, float roughness) {
    Material mat;
    mat.base_color_factor = base_color;
    mat.metallic_factor = metallic;
    mat.roughness_factor = roughness;
    return mat;
}

// `a` in node 0 and `b` in node 1, one submesh each, then finish(m).
void two_nodes(Mesh& m, Submesh a, std::string name_a, Submesh b, std::string name_b) {
    b.node = 1;
    m.submeshes = {std::move(a), std::move(b)};
    m.nodes = {node_for(m, std::move(name_a), 0, 1), node_for(m, std::move(name_b), 1, 1)};
    finish(m);
}

// The boxes as one submesh (indices rebased).
Submesh merged(const std::vector<Submesh>& parts) {
    Submesh s = parts.front();
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const Submesh& p = parts[i];
        for (std::size_t a = 0; a < kAttributeCount; ++a)
            s.attributes[a].insert(s.attributes[a].end(), p.attributes[a].begin(), p.attributes[a].end());
        for (const std::uint32_t k : p.indices) s.indices.push_back(k + s.vertex_count);
        s.vertex_count += p.vertex_count;
    }
    return s;
}

// Submeshes `parts`, one node each, named `names`, then finish(m).
void nodes_of(Mesh& m, std::vector<Submesh> parts, const std::vector<std::string>& names) {
    m.submeshes.clear();
    m.nodes.clear();
    for (std::size_t i = 0; i < parts.size(); ++i) {
        parts[i].node = static_cast<std::uint32_t>(i);
        m.submeshes.push_back(std::move(parts[i]));
    }
    for (std::size_t i = 0; i < names.size(); ++i)
        m.nodes.push_back(node_for(m, names[i], static_cast<std::uint32_t>(i), 1));
    finish(m);
}

}  // namespace

Mesh mixed_materials() {
    Mesh m;
    m.textures = {checker(true, {230, 120, 60, 255}, {250, 240, 220, 255}),    // base (sRGB)
                  checker(false, {0, 80, 255, 255}, {0, 200, 0, 255}),         // metallic-roughness
                  checker(false, {128, 128, 255, 255}, {160, 128, 230, 255}),  // normal
                  checker(true, {0, 0, 0, 255}, {255, 200, 40, 255})};         // emissive (sRGB)
    Material full;
    full.emissive_factor = {1, 1, 1};
    m.materials = {full, factors({0.3f, 0.6f, 0.9f, 1}, 0, 0.5f)};
    Submesh a = box({-1.6f, 0, -0.6f}, {-0.4f, 1.2f, 0.6f}, true);
    a.material = 0;
    a.textures = {0, 1, 2, 3, kNoTexture};
    Submesh b = box({0.4f, 0, -0.6f}, {1.6f, 1.2f, 0.6f}, false);
    b.material = 1;
    b.textures = {0, kNoTexture, kNoTexture, kNoTexture, kNoTexture};
    two_nodes(m, a, "FullPbr", b, "BaseOnly");
    return m;
}

Mesh cube_on_floor() {
    Mesh m;
    m.materials = {factors({0.8f, 0.2f, 0.2f, 1}, 0, 0.4f), factors({0.8f, 0.8f, 0.8f, 1}, 0, 0.8f)};
    Submesh f = box({-3, -0.05f, -3}, {3, 0, 3}, false);
    f.material = 1;
    two_nodes(m, box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}, false), "Cube", f, "Floor");
    return m;
}

Mesh instanced_grid() {
    Mesh m;
    m.materials = {factors({0.9f, 0.7f, 0.3f, 1}, 1, 0.35f)};
    m.submeshes = {box({-0.3f, -0.3f, -0.3f}, {0.3f, 0.3f, 0.3f}, false)};
    Node n = node_for(m, "Grid", 0, 1);
    n.first_instance = 0;
    n.instance_count = 256;
    n.aabb_min = {-7.8f, -0.3f, -7.8f};
    n.aabb_max = {7.8f, 0.3f, 7.8f};
    for (int z = 0; z < 16; ++z)
        for (int x = 0; x < 16; ++x) {
            Instance inst;
            inst.world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(x) - 7.5f, 0, float(z) - 7.5f, 1};
            inst.source_node = static_cast<std::uint32_t>(z * 16 + x);
            m.instances.push_back(inst);
        }
    m.nodes = {n};
    finish(m);
    return m;
}

Mesh morph_cube() {
    Mesh m;
    m.materials = {factors({0.3f, 0.8f, 0.4f, 1}, 0, 0.5f)};
    Submesh s = box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}, false);
    s.morph_first_target = 0;
    s.morph_target_count = 1;
    s.morph_base_texel = 0;
    s.morph_texels_per_vertex = 2;
    m.morph.width = 64;
    m.morph.height = 1;
    m.morph.encoding = MorphEncoding::Rgba16f;
    m.morph.targets = {{"lift", 0.0f, 0.0f}};
    for (std::uint32_t v = 0; v < 24; ++v) {
        const float y = s.attributes[kPos][v * 3 + 1];
        const float delta[2][4] = {{0, y > 0.5f ? 0.5f : 0.0f, 0, 0}, {0, 0, 0, 0}};
        for (const auto& texel : delta)
            for (float c : texel) {
                const std::uint16_t hbits = fmt::float_to_half(c);
                m.morph.texels.push_back(static_cast<std::uint8_t>(hbits & 0xff));
                m.morph.texels.push_back(static_cast<std::uint8_t>(hbits >> 8));
            }
    }
    m.morph.texels.resize(64 * 8, 0);
    m.submeshes = {s};
    Node n = node_for(m, "MorphCube", 0, 1);
    n.aabb_max[1] = 1.5f;  // covers the target at weight 1
    m.nodes = {n};
    finish(m);
    return m;
}

Mesh furnace_spheres(int columns) {
    Mesh m;
    for (int row = 0; row < 2; ++row)
        for (int c = 0; c < columns; ++c) {
            m.materials.push_back(
                factors({1, 1, 1, 1}, row == 0 ? 1.0f : 0.0f,
                        columns > 1 ? static_cast<float>(c) / static_cast<float>(columns - 1) : 0.5f));
            Submesh s =
                sphere({static_cast<float>(c) - 0.5f * static_cast<float>(columns - 1), row == 0 ? 0.5f : -0.5f, 0},
                       0.4f, 16, 24);
            s.node = static_cast<std::uint32_t>(m.nodes.size());
            s.material = static_cast<std::uint32_t>(m.materials.size() - 1);
            m.submeshes.push_back(s);
            m.nodes.push_back(node_for(m, "Sphere" + std::to_string(m.nodes.size()), s.node, 1));
        }
    finish(m);
    return m;
}

Mesh near_and_far() {
    Mesh m;
    m.materials = {Material{}};
    two_nodes(m, box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, false), "Near",
              box({999.5f, -0.5f, -0.5f}, {1000.5f, 0.5f, 0.5f}, false), "Far");
    return m;
}

Mesh far_cubes() {
    Mesh m;
    m.materials = {factors({0.8f, 0.3f, 0.2f, 1}, 0, 0.5f)};
    std::vector<Submesh> parts = {box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, false)};
    std::vector<std::string> names = {"Small"};
    const char* axis = "xyz";
    for (int a = 0; a < 3; ++a)
        for (const float sign : {1.0f, -1.0f}) {
            std::array<float, 3> lo{-0.5f, -0.5f, -0.5f}, hi{0.5f, 0.5f, 0.5f};
            lo[static_cast<std::size_t>(a)] += 1000 * sign;
            hi[static_cast<std::size_t>(a)] += 1000 * sign;
            parts.push_back(box(lo, hi, false));
            names.push_back(std::string("Far") + (sign > 0 ? "+" : "-") + axis[a]);
        }
    nodes_of(m, std::move(parts), names);
    return m;
}

Mesh cube_floor_wall() {
    Mesh m;
    m.materials = {factors({0.8f, 0.2f, 0.2f, 1}, 0, 0.4f), factors({0.8f, 0.8f, 0.8f, 1}, 0, 0.8f)};
    Submesh floor = box({-3, -0.05f, -3}, {3, 0, 3}, false), wall = box({-3, 0, -3.05f}, {3, 3, -3}, false);
    floor.material = wall.material = 1;
    nodes_of(m, {box({-0.5f, 0.6f, -1.5f}, {0.5f, 1.6f, -0.5f}, false), floor, wall}, {"Cube", "Floor", "Wall"});
    return m;
}

Mesh cube_floor_aside() {
    Mesh m;
    m.materials = {factors({0.8f, 0.2f, 0.2f, 1}, 0, 0.4f), factors({0.8f, 0.8f, 0.8f, 1}, 0, 0.8f)};
    Submesh floor = box({-3, -0.05f, -3}, {3, 0, 3}, false);
    floor.material = 1;
    nodes_of(
        m, {box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}, false), floor, box({-2.8f, 0, -0.3f}, {-2.2f, 0.6f, 0.3f}, false)},
        {"Cube", "Floor", "Aside"});
    return m;
}

Mesh long_scene() {
    Mesh m;
    m.materials = {factors({0.8f, 0.8f, 0.8f, 1}, 0, 0.8f), factors({0.3f, 0.4f, 0.8f, 1}, 0, 0.5f)};
    std::vector<Submesh> posts;
    for (int k = 0; k < 30; ++k) {
        const float z = -4.0f * static_cast<float>(k);
        for (const float x : {-1.5f, 1.5f})
            posts.push_back(box({x - 0.1f, 0, z - 0.1f}, {x + 0.1f, 1.5f, z + 0.1f}, false));
    }
    Submesh p = merged(posts);
    p.material = 1;
    nodes_of(m, {box({-2, -0.05f, -118}, {2, 0, 2}, false), p}, {"Floor", "Posts"});
    return m;
}

ltc::Tables cosine_ltc() {
    ltc::Tables t;
    t.size = 8;
    t.min_alpha = 1e-4f;
    t.max_theta_deg = 89.5f;
    for (std::uint32_t y = 0; y < t.size; ++y)
        for (std::uint32_t x = 0; x < t.size; ++x) {
            t.ltc1.push_back({1, 0, 0, 1});
            // z on its own axes: x = z_F * 0.5 + 0.5; the unclipped ratio is z_F (>= 0 here).
            const float zf = 2.0f * static_cast<float>(x) / static_cast<float>(t.size - 1) - 1.0f;
            t.ltc2.push_back({1, 0, std::max(zf, 0.0f), 0});
        }
    return t;
}

}  // namespace verve::runtime::test
