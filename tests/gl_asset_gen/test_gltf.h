// Test helpers: small glTF documents written in the test, with their binary data inline.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base64.h"
#include "verve/gl_asset_gen/load/load.h"

namespace verve::gl_asset_gen::test {

// Base64 text of `in` (base64.h, shared with the reference reader).
inline std::string base64(const std::vector<std::uint8_t>& in) {
    return b64::encode(in);
}

// A 1x1 RGBA PNG (red, alpha 127), as a data URI.
inline const char* kPngDataUri =
    "data:image/"
    "png;base64,"
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==";

// The bytes of base64 text (base64.h).
inline std::vector<std::uint8_t> unbase64(const std::string& text) {
    return b64::decode(text);
}

// The bytes of kPngDataUri.
inline std::vector<std::uint8_t> png_bytes() {
    const std::string uri = kPngDataUri;
    return unbase64(uri.substr(uri.find(',') + 1));
}

// A growing binary buffer; append() returns the byte offset (4-byte aligned).
struct Bin {
    std::vector<std::uint8_t> bytes;
    template <class T>
    std::size_t append(const std::vector<T>& values) {
        while (bytes.size() % 4 != 0) bytes.push_back(0);
        const std::size_t offset = bytes.size();
        bytes.resize(offset + values.size() * sizeof(T));
        std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(T));
        return offset;
    }
    std::string uri() const { return "data:application/octet-stream;base64," + base64(bytes); }
};

// Loads a glTF JSON document (with "buffers" already filled in) from memory.
inline std::optional<Document> load_json(const nlohmann::json& j, diag::Reporter& reporter) {
    const std::string text = j.dump();
    const std::vector<std::uint8_t> bytes(text.begin(), text.end());
    return load_from_memory(bytes, "test.gltf", ".", reporter);
}

// One quad (two triangles) in the z = 0 plane with normals +Z and UVs (u = x, v = 1 - y), as a
// glTF JSON document: mesh 0 used by node 0, with `node` merged into the node object.
inline nlohmann::json quad_document(const nlohmann::json& node = nlohmann::json::object(), int material = -1) {
    Bin bin;
    const std::vector<float> pos{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<float> nrm{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> uv{0, 1, 1, 1, 1, 0, 0, 0};
    const std::vector<std::uint16_t> idx{0, 1, 2, 0, 2, 3};
    const auto op = bin.append(pos), on = bin.append(nrm), ou = bin.append(uv), oi = bin.append(idx);
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", op}, {"byteLength", 48}},
                        {{"buffer", 0}, {"byteOffset", on}, {"byteLength", 48}},
                        {{"buffer", 0}, {"byteOffset", ou}, {"byteLength", 32}},
                        {{"buffer", 0}, {"byteOffset", oi}, {"byteLength", 12}}};
    j["accessors"] = {{{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", 4},
                       {"type", "VEC3"},
                       {"min", {0, 0, 0}},
                       {"max", {1, 1, 0}}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                      {{"bufferView", 2}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
                      {{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}};
    nlohmann::json prim = {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}};
    if (material >= 0) prim["material"] = material;
    j["meshes"] = {{{"primitives", {prim}}}};
    nlohmann::json n = node;
    n["mesh"] = 0;
    j["nodes"] = {n};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    return j;
}

}  // namespace verve::gl_asset_gen::test
