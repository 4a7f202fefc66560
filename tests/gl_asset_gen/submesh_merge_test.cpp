// Submesh merging (submesh_merge.h): the rules against brute-force expectations. A model
// compiled with merging (within nodes with --keep-nodes, across nodes by default) and with
// --keep-submeshes draws the same world-space triangles (every corner's position, normal, uv and
// colour) per material and stream set (and node, with --keep-nodes); only the grouping differs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "test_gltf.h"
#include "verve/gl_asset_gen/geometry/submesh_merge.h"
#include "verve/gl_asset_gen/geometry/variants.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
namespace vm = verve::vmesh;

namespace {

// Node 0 (translated, rotated, scaled) draws mesh 0 with six primitives, quads each at its own
// place: materials 0, 1, 0, 0 with COLOR_0, none, and 2 (BLEND) twice. Node 1 draws mesh 1, two
// primitives of material 0. Node 2 draws mesh 2, two morphed primitives of material 0.
nlohmann::json merge_document() {
    test::Bin bin;
    nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
    auto accessor = [&](const auto& values, int count, const char* type, int component) {
        const auto offset = bin.append(values);
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(values[0])}});
        nlohmann::json a = {
            {"bufferView", views.size() - 1}, {"componentType", component}, {"count", count}, {"type", type}};
        accessors.push_back(a);
        return static_cast<int>(accessors.size() - 1);
    };
    const std::vector<std::uint16_t> idx{0, 1, 2, 0, 2, 3};
    const int indices = accessor(idx, 6, "SCALAR", 5123);
    const int normals = accessor(std::vector<float>{0, 0, 1, 0, 0.6f, 0.8f, 0, 0, 1, 0.6f, 0, 0.8f}, 4, "VEC3", 5126);
    const int uvs = accessor(std::vector<float>{0, 1, 1, 1, 1, 0, 0.5f, 0.25f}, 4, "VEC2", 5126);
    const int colors = accessor(std::vector<float>{1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 0.5f, 1, 1, 1, 1}, 4, "VEC4", 5126);
    auto primitive = [&](int k, int material, bool color) {
        const float x = static_cast<float>(k) * 1.5f, y = static_cast<float>(k % 3) * 0.25f;
        const std::vector<float> pos{x, y, 0, x + 1, y, 0.1f, x + 1, y + 1, 0, x, y + 1, -0.2f};
        const int p = accessor(pos, 4, "VEC3", 5126);
        accessors[static_cast<std::size_t>(p)]["min"] = {x, y, -0.2f};
        accessors[static_cast<std::size_t>(p)]["max"] = {x + 1, y + 1, 0.1f};
        nlohmann::json prim = {{"attributes", {{"POSITION", p}, {"NORMAL", normals}, {"TEXCOORD_0", uvs}}},
                               {"indices", indices}};
        if (color) prim["attributes"]["COLOR_0"] = colors;
        if (material >= 0) prim["material"] = material;
        return prim;
    };
    nlohmann::json mesh0 = {
        {"primitives",
         {primitive(0, 0, false), primitive(1, 1, false), primitive(2, 0, false), primitive(3, 0, true),
          primitive(4, -1, false), primitive(5, 2, false), primitive(6, 2, false)}}};
    nlohmann::json mesh1 = {{"primitives", {primitive(7, 0, false), primitive(8, 0, false)}}};
    const int delta = accessor(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, 4, "VEC3", 5126);
    nlohmann::json morphed0 = primitive(9, 0, false), morphed1 = primitive(10, 0, false);
    morphed0["targets"] = morphed1["targets"] = {{{"POSITION", delta}}};
    nlohmann::json mesh2 = {{"primitives", {morphed0, morphed1}}, {"weights", {0.5}}};
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = views;
    j["accessors"] = accessors;
    j["materials"] = {{{"name", "a"}, {"pbrMetallicRoughness", {{"roughnessFactor", 0.25}}}},
                      {{"name", "b"}, {"pbrMetallicRoughness", {{"roughnessFactor", 0.75}}}},
                      {{"name", "c"}, {"alphaMode", "BLEND"}}};
    j["meshes"] = {mesh0, mesh1, mesh2};
    j["nodes"] = {
        {{"name", "n0"}, {"mesh", 0}, {"translation", {1, 2, 3}}, {"rotation", {0, 0.6, 0, 0.8}}, {"scale", {2, 2, 2}}},
        {{"name", "n1"}, {"mesh", 1}, {"translation", {0, -3, 0}}},
        {{"name", "n2"}, {"mesh", 2}, {"translation", {0, 3, 0}}}};
    j["scenes"] = {{{"nodes", {0, 1, 2}}}};
    j["scene"] = 0;
    return j;
}

enum class Merge { KeepSubmeshes, KeepNodes, Default };

vm::Mesh compile_merge_document(Merge merge) {
    verve::diag::Reporter r;
    auto doc = test::load_json(merge_document(), r);
    REQUIRE(doc);
    Options o;
    o.keep_submeshes = merge == Merge::KeepSubmeshes;
    o.keep_nodes = merge == Merge::KeepNodes;
    o.geometry.level = GeometryLevel::Raw;  // float streams: the triangles compare exactly
    auto c = compile(*doc, o, r);
    if (!c) r.print(std::cerr);
    REQUIRE(c);
    CHECK(c->stats.submeshes_merged == (merge == Merge::KeepSubmeshes ? 0u : merge == Merge::KeepNodes ? 2u : 3u));
    return std::move(c->mesh);
}

// Per (node, material, stream set): the sorted list of triangles, each its 3 corners' every value;
// `by_node` false: every node's under node 0 (world space, whatever node draws them).
using Triangles = std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::vector<std::vector<float>>>;
Triangles triangles_of(const vm::Mesh& m, bool by_node = true) {
    Triangles out;
    for (const vm::Submesh& s : m.submeshes) {
        std::uint32_t streams = 0;
        for (std::size_t a = 0; a < vm::kAttributeCount; ++a)
            if (!s.attributes[a].empty()) streams |= 1u << a;
        auto& list = out[{by_node ? s.node : 0u, s.material, streams}];
        for (std::size_t t = 0; t + 2 < s.indices.size(); t += 3) {
            std::vector<float> tri;
            for (std::size_t c = 0; c < 3; ++c) {
                const std::uint32_t v = s.indices[t + c];
                for (std::size_t a = 0; a < vm::kAttributeCount; ++a) {
                    const std::size_t n = s.attributes[a].size() / s.vertex_count;
                    for (std::size_t k = 0; k < n; ++k) tri.push_back(s.attributes[a][v * n + k]);
                }
            }
            list.push_back(tri);
        }
    }
    for (auto& [key, list] : out) std::sort(list.begin(), list.end());
    return out;
}

// Brute force: every submesh's positions lie in its node's box, and (`exact`, for nodes without
// morph targets) the box is the smallest that holds them.
void check_node_boxes(const vm::Mesh& m) {
    for (std::size_t n = 0; n < m.nodes.size(); ++n) {
        const vm::Node& node = m.nodes[n];
        std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
        bool morphed = false;
        for (std::uint32_t k = node.first_submesh; k < node.first_submesh + node.submesh_count; ++k) {
            const vm::Submesh& s = m.submeshes[k];
            CHECK(s.node == n);
            morphed = morphed || s.morph_target_count > 0;
            const auto& p = s.attributes[static_cast<std::size_t>(vm::Attribute::Position)];
            for (std::size_t v = 0; v < p.size(); ++v) {
                lo[v % 3] = std::min(lo[v % 3], p[v]);
                hi[v % 3] = std::max(hi[v % 3], p[v]);
            }
        }
        INFO("node " << n);
        for (std::size_t a = 0; a < 3; ++a) {
            CHECK(node.aabb_min[a] <= lo[a]);
            CHECK(node.aabb_max[a] >= hi[a]);
            if (!morphed) CHECK(node.aabb_min[a] == lo[a]);
            if (!morphed) CHECK(node.aabb_max[a] == hi[a]);
        }
    }
}

}  // namespace

TEST_CASE("merge: the merged submeshes draw exactly the union of the kept ones' world-space triangles", "[merge]") {
    const vm::Mesh kept = compile_merge_document(Merge::KeepSubmeshes),
                   merged = compile_merge_document(Merge::KeepNodes);
    // Kept: 7 + 2 + 2 submeshes. Merged: node 0 has materials 0 (two parts), 1, 0 with colours,
    // none, and the two BLEND ones apart; node 1 one; node 2's morphed parts stay apart.
    CHECK(kept.submeshes.size() == 11);
    CHECK(merged.submeshes.size() == 9);
    REQUIRE(merged.nodes.size() == 3);
    CHECK(merged.nodes[0].submesh_count == 6);
    CHECK(merged.nodes[1].submesh_count == 1);
    CHECK(merged.nodes[2].submesh_count == 2);
    for (std::size_t n = 0; n < 3; ++n) {
        CHECK(merged.nodes[n].name == kept.nodes[n].name);
        CHECK(merged.nodes[n].aabb_min == kept.nodes[n].aabb_min);
        CHECK(merged.nodes[n].aabb_max == kept.nodes[n].aabb_max);
    }
    CHECK(triangles_of(merged) == triangles_of(kept));
    // The morphed parts keep their targets; the BLEND parts stay two.
    std::size_t morphed = 0, blended = 0;
    for (const vm::Submesh& s : merged.submeshes) {
        morphed += s.morph_target_count > 0;
        blended += merged.materials[s.material].alpha_mode == vm::AlphaMode::Blend;
    }
    CHECK(morphed == 2);
    CHECK(blended == 2);
}

TEST_CASE("merge: across nodes, the same world-space triangles, merged parts in one unnamed node", "[merge]") {
    const vm::Mesh kept = compile_merge_document(Merge::KeepSubmeshes), merged = compile_merge_document(Merge::Default);
    // Material 0's plain parts (n0's primitives 0 and 2, n1's two) are one submesh of the combined
    // node, listed after n0; n1 has nothing left and is dropped; n0 keeps material 1, the coloured
    // part, the default material and the two BLEND parts; n2's morphed parts stay in n2.
    REQUIRE(merged.nodes.size() == 3);
    CHECK(merged.nodes[0].name == "n0");
    CHECK(merged.nodes[0].submesh_count == 5);
    CHECK(merged.nodes[1].name.empty());
    CHECK(merged.nodes[1].submesh_count == 1);
    CHECK(merged.nodes[2].name == "n2");
    CHECK(merged.nodes[2].submesh_count == 2);
    CHECK(merged.submeshes[5].vertex_count == 16);
    CHECK(triangles_of(merged, false) == triangles_of(kept, false));
    check_node_boxes(merged);
    check_node_boxes(kept);
    // n2's box, with its morph targets, is the kept compile's.
    CHECK(merged.nodes[2].aabb_min == kept.nodes[2].aabb_min);
    CHECK(merged.nodes[2].aabb_max == kept.nodes[2].aabb_max);
}

TEST_CASE("merge: the node plan against hand-worked groupings", "[merge]") {
    MergeKey a{true, 0, {0, -1, -1, -1, -1}, 0b11};
    MergeKey b = a;
    b.material = 1;
    using Plan = std::vector<NodeGroups>;
    const std::vector<std::uint32_t> four(6, 4);
    // Nodes 0, 1, 2: a|b, a, b|a|b. Across nodes: {0, 2, 4} and {1, 3, 5} span nodes, combined after node 0.
    const std::vector<MergeKey> keys{a, b, a, b, a, b};
    const std::vector<std::size_t> nodes{0, 0, 1, 2, 2, 2};
    CHECK(plan_merged_nodes(keys, four, nodes, std::vector<bool>(6, false), 3) ==
          Plan{{kCombinedNode, {{0, 2, 4}, {1, 3, 5}}}});
    // Node 1 apart (instanced or --keep-nodes): its part stays; node 2's b parts merge only with node 0's.
    CHECK(plan_merged_nodes(keys, four, nodes, {false, false, true, false, false, false}, 3) ==
          Plan{{kCombinedNode, {{0, 4}, {1, 3, 5}}}, {1, {{2}}}});
    // Everything apart: per node, as --keep-nodes.
    CHECK(plan_merged_nodes(keys, four, nodes, std::vector<bool>(6, true), 3) ==
          Plan{{0, {{0}, {1}}}, {1, {{2}}}, {2, {{3, 5}, {4}}}});
    // A group within one node stays there, in the order of first parts; the combined node follows
    // the node of its first group's first part (node 1 here), and node 0 keeps only its own.
    const std::vector<MergeKey> keys2{b, a, a, a};
    CHECK(plan_merged_nodes(keys2, {4, 4, 4, 4}, {0, 1, 1, 2}, std::vector<bool>(4, false), 3) ==
          Plan{{0, {{0}}}, {kCombinedNode, {{1, 2, 3}}}});
    // The vertex limit holds across nodes too.
    CHECK(plan_merged_nodes({a, a}, {40000, 30000}, {0, 1}, {false, false}, 2) == Plan{{0, {{0}}}, {1, {{1}}}});
}

TEST_CASE("merge: an all-white colour stream is left out (both runtimes draw an absent one white)", "[merge]") {
    Geometry g;
    g.vertex_count = 2;
    g.position = {0, 0, 0, 1, 0, 0};
    g.color = {1, 1, 1, 1, 1, 1, 1, 1};
    prune_streams(g, StreamNeeds{});
    CHECK(g.color.empty());
    g.color = {1, 1, 1, 1, 1, 1, 0.999f, 1};
    prune_streams(g, StreamNeeds{});
    CHECK(g.color.size() == 8);
}

TEST_CASE("merge: groups follow the key and the vertex limit, in order of their first part", "[merge]") {
    MergeKey a{true, 0, {0, -1, -1, -1, -1}, 0b1011};
    MergeKey b = a;
    b.material = 1;
    MergeKey apart = a;
    apart.mergeable = false;
    using Groups = std::vector<std::vector<std::size_t>>;
    CHECK(merge_groups({a, b, a, apart, apart, a}, {4, 4, 4, 4, 4, 4}) == Groups{{0, 2, 5}, {1}, {3}, {4}});
    // The u16 limit: a part that would take a group past it starts (or joins) another.
    CHECK(merge_groups({a, a, a, a}, {40000, 30000, 20000, 30000}) == Groups{{0, 2}, {1, 3}});
    CHECK(merge_groups({a, a}, {65535, 1}) == Groups{{0}, {1}});
    // The key: streams, textures and instancing all part of it.
    verve::gl_asset_gen::Geometry g;
    g.vertex_count = 1;
    g.position = {0, 0, 0};
    g.normal = {0, 0, 1};
    const Slots none{-1, -1, -1, -1, -1};
    CHECK(merge_key(g, 0, none, {}).streams == 0b11);
    CHECK(merge_key(g, 0, none, {}).mergeable);
    CHECK_FALSE(merge_key(g, 0, none, {.instanced = true}).mergeable);
    CHECK_FALSE(merge_key(g, 0, none, {.blended = true}).mergeable);
    CHECK_FALSE(merge_key(g, 0, none, {.keep_submeshes = true}).mergeable);
    g.targets.emplace_back();
    CHECK_FALSE(merge_key(g, 0, none, {}).mergeable);
}

TEST_CASE("merge: appended geometry keeps every vertex and offsets the indices", "[merge]") {
    Geometry a, b;
    a.vertex_count = 2;
    a.position = {0, 0, 0, 1, 0, 0};
    a.uv0 = {0, 0, 1, 0};
    a.indices = {0, 1, 1};
    b.vertex_count = 3;
    b.position = {5, 5, 5, 6, 5, 5, 6, 6, 5};
    b.uv0 = {0, 1, 1, 1, 1, 0};
    b.indices = {0, 1, 2};
    append_geometry(a, b);
    CHECK(a.vertex_count == 5);
    CHECK(a.position.size() == 15);
    CHECK(a.uv0 == std::vector<float>{0, 0, 1, 0, 0, 1, 1, 1, 1, 0});
    CHECK(a.indices == std::vector<std::uint32_t>{0, 1, 1, 2, 3, 4});
}

namespace {

// The rule of merge_groups written out as it reads: each part scans every earlier group (the
// quadratic reference the hash map and first-fit tree must agree with).
std::vector<std::vector<std::size_t>> brute_force_groups(const std::vector<MergeKey>& keys,
                                                         const std::vector<std::uint32_t>& counts,
                                                         std::uint32_t max_vertices) {
    std::vector<std::vector<std::size_t>> groups;
    std::vector<std::uint64_t> totals;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        std::size_t joined = groups.size();
        for (std::size_t g = 0; keys[i].mergeable && g < groups.size(); ++g) {
            if (keys[groups[g].front()] == keys[i] && totals[g] + counts[i] <= max_vertices) {
                joined = g;
                break;
            }
        }
        if (joined == groups.size()) {
            groups.emplace_back();
            totals.push_back(0);
        }
        groups[joined].push_back(i);
        totals[joined] += counts[i];
    }
    return groups;
}

}  // namespace

TEST_CASE("merge: 5,000 parts group as the brute-force first fit does", "[merge][scale]") {
    // Few keys, sizes from 1 to 40,000 vertices (groups fill and later small parts go back to
    // earlier ones), some parts not mergeable: every path of the first-fit search.
    std::uint64_t state = 12345;
    const auto next = [&state](std::uint64_t n) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return (state >> 33) % n;
    };
    std::vector<MergeKey> keys;
    std::vector<std::uint32_t> counts;
    for (std::size_t i = 0; i < 5000; ++i) {
        MergeKey k{next(10) != 0, static_cast<std::uint32_t>(next(3)), {-1, -1, -1, -1, -1}, 1};
        k.textures[0] = static_cast<std::int32_t>(next(2)) - 1;
        keys.push_back(k);
        counts.push_back(next(4) == 0 ? 1 + static_cast<std::uint32_t>(next(40000))
                                      : 1 + static_cast<std::uint32_t>(next(300)));
    }
    for (std::uint32_t limit : {65535u, 1000u}) {
        INFO("limit " << limit);
        const auto groups = merge_groups(keys, counts, limit);
        CHECK(groups == brute_force_groups(keys, counts, limit));
        CHECK(groups.size() < keys.size());  // the case merges
    }
}
