// Decompress: the JSON fixups tinygltf needs before parsing, and the driver that runs
// the meshopt and Draco decoders after it (see decompress.h).
#include "verve/gl_asset_gen/load/decompress.h"

#include <cstring>
#include <string_view>

#include <nlohmann/json.hpp>

#include "decompress_common.h"

namespace verve::gl_asset_gen {
namespace {

using decompress_detail::kDraco;
using nlohmann::json;

constexpr const char* kMeshoptNames[] = {"EXT_meshopt_compression", "KHR_meshopt_compression"};
// Three zero bytes: tinygltf rejects an empty data: URI, and a buffer without a uri in a .gltf.
constexpr const char* kPlaceholderUri = "data:application/octet-stream;base64,AAAA";

bool has_meshopt_extension(const json& object) {
    if (!object.is_object()) return false;
    const auto ext = object.find("extensions");
    if (ext == object.end() || !ext->is_object()) return false;
    for (const char* name : kMeshoptNames) {
        if (ext->contains(name)) return true;
    }
    return false;
}

bool is_fallback_buffer(const json& buffer) {
    const auto ext = buffer.find("extensions");
    if (ext == buffer.end() || !ext->is_object()) return false;
    for (const char* name : kMeshoptNames) {
        const auto e = ext->find(name);
        if (e != ext->end() && e->is_object()) {
            const auto f = e->find("fallback");
            if (f != e->end() && f->is_boolean() && f->get<bool>()) return true;
        }
    }
    return false;
}

// Rewrites `j` in place; returns whether anything changed.
bool fix_for_parser(json& j, bool binary, ParserFixups& fixups) {
    bool changed = false;
    auto buffers = j.find("buffers");
    auto views = j.find("bufferViews");
    if (buffers != j.end() && buffers->is_array()) {
        // Buffers a meshopt view names as its (uncompressed) parent.
        std::vector<bool> parent(buffers->size(), false);
        if (views != j.end() && views->is_array()) {
            for (const auto& v : *views) {
                if (!has_meshopt_extension(v)) continue;
                const auto b = v.find("buffer");
                if (b != v.end() && b->is_number_unsigned() && b->get<std::size_t>() < parent.size())
                    parent[b->get<std::size_t>()] = true;
            }
        }
        for (std::size_t i = 0; i < buffers->size(); ++i) {
            json& buffer = (*buffers)[i];
            if (!buffer.is_object()) continue;
            const bool no_uri = !buffer.contains("uri");
            const bool glb_bin = binary && i == 0 && no_uri;
            if (is_fallback_buffer(buffer) || (no_uri && !glb_bin && parent[i])) {
                buffer["uri"] = kPlaceholderUri;
                buffer["byteLength"] = 3;
                fixups.placeholder_buffers.push_back(static_cast<int>(i));
                changed = true;
            }
        }
    }
    // Draco index accessors without a buffer view (tinygltf requires one for primitive.indices).
    auto meshes = j.find("meshes");
    auto accessors = j.find("accessors");
    if (meshes == j.end() || !meshes->is_array() || accessors == j.end() || !accessors->is_array()) return changed;
    for (const auto& mesh : *meshes) {
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        for (const auto& prim : mesh["primitives"]) {
            if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
                !prim["extensions"].contains(kDraco) || !prim.contains("indices") ||
                !prim["indices"].is_number_unsigned())
                continue;
            const auto a = prim["indices"].get<std::size_t>();
            if (a >= accessors->size() || !(*accessors)[a].is_object() || (*accessors)[a].contains("bufferView"))
                continue;
            if (views == j.end() || !views->is_array()) {
                j["bufferViews"] = json::array();
                views = j.find("bufferViews");
            }
            if (fixups.temporary_view < 0) {
                fixups.temporary_view = static_cast<int>(views->size());
                views->push_back(json{{"buffer", 0}, {"byteLength", 1}});
            }
            (*accessors)[a]["bufferView"] = fixups.temporary_view;
            fixups.viewless_accessors.push_back(static_cast<int>(a));
            changed = true;
        }
    }
    return changed;
}

void put_u32(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t v) {
    std::memcpy(out.data() + at, &v, 4);
}

}  // namespace

std::optional<ParserFixups> prepare_compressed(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                               diag::Reporter& reporter) {
    ParserFixups fixups;
    std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::size_t json_end = bytes.size();  // one past the JSON chunk's data (GLB)
    if (binary) {
        if (bytes.size() < 20) return fixups;  // the parser reports the broken GLB
        std::uint32_t length = 0;
        std::memcpy(&length, bytes.data() + 12, 4);
        if (length > bytes.size() - 20) return fixups;
        text = text.substr(20, length);
        json_end = 20 + std::size_t{length};
    }
    if (text.find("meshopt_compression") == std::string_view::npos && text.find(kDraco) == std::string_view::npos)
        return fixups;
    json j = json::parse(text.begin(), text.end(), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return fixups;
    if (!fix_for_parser(j, binary, fixups)) return fixups;

    std::string dumped = j.dump(-1, ' ', false, json::error_handler_t::replace);
    if (!binary) {
        fixups.bytes.assign(dumped.begin(), dumped.end());
        return fixups;
    }
    while (dumped.size() % 4 != 0) dumped.push_back(' ');  // GLB chunks are 4-byte aligned
    const std::size_t rest = bytes.size() - json_end;
    const std::uint64_t total = 20 + std::uint64_t{dumped.size()} + rest;
    if (total > 0xffffffffu) {
        reporter.error("GltfParseError", file, "", "the file is larger than 4 GiB");
        return std::nullopt;
    }
    fixups.bytes.resize(static_cast<std::size_t>(total));
    std::memcpy(fixups.bytes.data(), bytes.data(), 12);
    put_u32(fixups.bytes, 8, static_cast<std::uint32_t>(total));
    put_u32(fixups.bytes, 12, static_cast<std::uint32_t>(dumped.size()));
    std::memcpy(fixups.bytes.data() + 16, bytes.data() + 16, 4);  // chunk type JSON
    std::memcpy(fixups.bytes.data() + 20, dumped.data(), dumped.size());
    if (rest > 0) std::memcpy(fixups.bytes.data() + 20 + dumped.size(), bytes.data() + json_end, rest);
    return fixups;
}

bool decompress(Document& doc, const ParserFixups& fixups, diag::Reporter& reporter) {
    auto& m = doc.model;
    std::vector<bool> placeholder(m.buffers.size(), false);
    for (int b : fixups.placeholder_buffers) {
        if (b < 0 || static_cast<std::size_t>(b) >= m.buffers.size()) continue;
        m.buffers[static_cast<std::size_t>(b)].data.clear();
        m.buffers[static_cast<std::size_t>(b)].uri.clear();
        placeholder[static_cast<std::size_t>(b)] = true;
    }
    for (int a : fixups.viewless_accessors) {
        if (a >= 0 && static_cast<std::size_t>(a) < m.accessors.size())
            m.accessors[static_cast<std::size_t>(a)].bufferView = -1;
    }
    if (fixups.temporary_view >= 0 && m.bufferViews.size() == static_cast<std::size_t>(fixups.temporary_view) + 1)
        m.bufferViews.pop_back();
    // A view that failed to decode must not be read by Draco.
    if (!decode_meshopt(doc, placeholder, reporter)) return false;
    return decode_draco(doc, reporter);
}

}  // namespace verve::gl_asset_gen
