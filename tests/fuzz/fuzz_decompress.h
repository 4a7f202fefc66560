// The .glb around a fuzzed compressed stream (fuzz_decompress.cpp, write_decompress_seeds.cpp).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace verve::fuzz {

// Routes: meshopt ATTRIBUTES (float positions, stride 12), ATTRIBUTES + OCTAHEDRAL (int8 normals,
// stride 4), ATTRIBUTES + QUATERNION (stride 8), ATTRIBUTES + EXPONENTIAL (stride 8), TRIANGLES
// (u16), INDICES (u32), and Draco (POSITION id 0, NORMAL id 1, u32 indices).
inline constexpr int kRoutes = 7;

// A .glb whose BIN chunk is `stream` and whose JSON sends it through route `route % kRoutes`,
// `count` elements (Draco: points; indices are count * 3).
inline std::vector<std::uint8_t> wrap_stream(std::uint8_t route, std::uint32_t count,
                                             const std::vector<std::uint8_t>& stream) {
    using nlohmann::json;
    const int r = route % kRoutes;
    const std::uint32_t vertices = 256;  // plain (zero) positions for the index routes
    json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", stream.size()}}, {{"byteLength", 1u << 24}}};
    json prim;
    if (r < 6) {
        static const char* modes[] = {"ATTRIBUTES", "ATTRIBUTES", "ATTRIBUTES", "ATTRIBUTES", "TRIANGLES", "INDICES"};
        static const char* filters[] = {"NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL", "NONE", "NONE"};
        static const std::uint32_t strides[] = {12, 4, 8, 8, 2, 4};
        const std::uint32_t stride = strides[r];
        const std::uint32_t n = r == 4 ? count / 3 * 3 : count;
        j["extensionsUsed"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
        j["bufferViews"] = {{{"buffer", 1},
                             {"byteLength", n * stride},
                             {"extensions",
                              {{"EXT_meshopt_compression",
                                {{"buffer", 0},
                                 {"byteLength", stream.size()},
                                 {"byteStride", stride},
                                 {"count", n},
                                 {"mode", modes[r]},
                                 {"filter", filters[r]}}}}}}};
        if (r < 4) j["bufferViews"][0]["byteStride"] = stride;
        static const int ctypes[] = {5126, 5120, 5122, 5126, 5123, 5125};
        static const char* types[] = {"VEC3", "VEC3", "VEC4", "VEC2", "SCALAR", "SCALAR"};
        json acc = {{"bufferView", 0}, {"componentType", ctypes[r]}, {"count", n}, {"type", types[r]}};
        if (r == 0) acc.update({{"min", {-1e30, -1e30, -1e30}}, {"max", {1e30, 1e30, 1e30}}});
        if (r == 1 || r == 2) acc["normalized"] = true;
        j["accessors"] = {acc,
                          {{"componentType", 5126},
                           {"count", r >= 4 ? vertices : n},
                           {"type", "VEC3"},
                           {"min", {0, 0, 0}},
                           {"max", {0, 0, 0}}}};
        if (r == 0) prim = {{"attributes", {{"POSITION", 0}}}};
        if (r == 1) prim = {{"attributes", {{"POSITION", 1}, {"NORMAL", 0}}}};
        if (r == 2 || r == 3) prim = {{"attributes", {{"POSITION", 1}}}};
        if (r >= 4) prim = {{"attributes", {{"POSITION", 1}}}, {"indices", 0}};
    } else {
        j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
        j["buffers"] = {{{"byteLength", stream.size()}}};
        j["bufferViews"] = {{{"buffer", 0}, {"byteLength", stream.size()}}};
        j["accessors"] = {{{"componentType", 5125}, {"count", count * 3}, {"type", "SCALAR"}},
                          {{"componentType", 5126},
                           {"count", count},
                           {"type", "VEC3"},
                           {"min", {-1e30, -1e30, -1e30}},
                           {"max", {1e30, 1e30, 1e30}}},
                          {{"componentType", 5126}, {"count", count}, {"type", "VEC3"}}};
        prim = {
            {"attributes", {{"POSITION", 1}, {"NORMAL", 2}}},
            {"indices", 0},
            {"extensions",
             {{"KHR_draco_mesh_compression", {{"bufferView", 0}, {"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}}}}}};
    }
    j["meshes"] = {{{"primitives", {prim}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;

    std::string text = j.dump();
    while (text.size() % 4) text.push_back(' ');
    std::vector<std::uint8_t> bin = stream;
    while (bin.size() % 4) bin.push_back(0);
    std::vector<std::uint8_t> out;
    auto u32 = [&out](std::uint32_t v) {
        const std::size_t at = out.size();
        out.resize(at + 4);
        std::memcpy(out.data() + at, &v, 4);
    };
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(0);  // total, patched below
    u32(static_cast<std::uint32_t>(text.size()));
    out.insert(out.end(), {'J', 'S', 'O', 'N'});
    out.insert(out.end(), text.begin(), text.end());
    u32(static_cast<std::uint32_t>(bin.size()));
    out.insert(out.end(), {'B', 'I', 'N', 0});
    out.insert(out.end(), bin.begin(), bin.end());
    const auto total = static_cast<std::uint32_t>(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

}  // namespace verve::fuzz
