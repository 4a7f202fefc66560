// Helpers the meshopt and Draco decoders share (private to gl_asset_gen/src).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

namespace verve::gl_asset_gen::decompress_detail {

// Largest decoded view or attribute: more than either codec produces from a real asset, small
// enough that a hostile count cannot exhaust memory.
inline constexpr std::uint64_t kMaxDecodedBytes = std::uint64_t{1} << 31;

inline constexpr const char* kDraco = "KHR_draco_mesh_compression";

// `object[key]` as a non-negative integer; false when absent or not one (tinygltf keeps large
// integers as doubles).
inline bool get_uint(const tinygltf::Value& object, const char* key, std::uint64_t& out) {
    if (!object.IsObject() || !object.Has(key)) return false;
    const tinygltf::Value& v = object.Get(key);
    if (!v.IsNumber()) return false;
    const double d = v.GetNumberAsDouble();
    if (!(d >= 0) || d > 9007199254740992.0 || std::floor(d) != d) return false;
    out = static_cast<std::uint64_t>(d);
    return true;
}

inline bool get_string(const tinygltf::Value& object, const char* key, std::string& out) {
    if (!object.IsObject() || !object.Has(key) || !object.Get(key).IsString()) return false;
    out = object.Get(key).Get<std::string>();
    return true;
}

// "/accessors/1, /accessors/4" for the accessors (or sparse parts) reading buffer view `view`,
// or "no accessor".
inline std::string readers_of_view(const tinygltf::Model& m, int view) {
    std::string out;
    std::size_t n = 0;
    for (std::size_t a = 0; a < m.accessors.size(); ++a) {
        const auto& acc = m.accessors[a];
        const bool reads =
            acc.bufferView == view ||
            (acc.sparse.isSparse && (acc.sparse.indices.bufferView == view || acc.sparse.values.bufferView == view));
        if (!reads) continue;
        if (n < 4) out += (n ? ", /accessors/" : "/accessors/") + std::to_string(a);
        ++n;
    }
    if (n > 4) out += " and " + std::to_string(n - 4) + " more";
    return n == 0 ? std::string("no accessor") : out;
}

// Appends `size` bytes at a 4-byte aligned offset of `data`; returns the offset.
inline std::size_t append_aligned(std::vector<unsigned char>& data, std::size_t size) {
    const std::size_t offset = (data.size() + 3) / 4 * 4;
    data.resize(offset + size);
    return offset;
}

// Appends a codec's decoded bytes as the model's last buffer, named `name`; the decoded views were
// pointed at it beforehand (its index: the buffer count before decoding).
inline void append_decoded_buffer(tinygltf::Model& m, const char* name, std::vector<unsigned char> data) {
    tinygltf::Buffer buffer;
    buffer.name = name;
    buffer.data = std::move(data);
    m.buffers.push_back(std::move(buffer));
}

}  // namespace verve::gl_asset_gen::decompress_detail
