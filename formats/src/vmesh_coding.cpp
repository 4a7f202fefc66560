// The meshoptimizer codecs (vmesh_coding.h). Debian's libmeshoptimizer 0.18 writes vertex codec
// version 0 and index codec version 1, the versions EXT_meshopt_compression and the npm decoder
// read; both are pinned here so a newer library keeps writing what the spec names.
#include "vmesh_coding.h"

#include <meshoptimizer.h>

#include <mutex>

namespace verve::vmesh {

namespace {

void pin_codec_versions() {
    static std::once_flag once;
    std::call_once(once, [] {
        meshopt_encodeVertexVersion(0);
        meshopt_encodeIndexVersion(1);
    });
}

std::string decode_failure(int code) {
    switch (code) {
        case -1: return "the coded bytes are malformed or truncated (meshopt error -1)";
        case -2: return "the codec version is not supported (meshopt error -2)";
        case -3: return "the coded bytes do not end where the data does (meshopt error -3)";
        default: return "meshopt error " + std::to_string(code);
    }
}

}  // namespace

std::vector<std::uint8_t> encode_vertices(std::span<const std::uint8_t> plain, std::size_t count, std::size_t stride) {
    pin_codec_versions();
    std::vector<std::uint8_t> out(meshopt_encodeVertexBufferBound(count, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), plain.data(), count, stride));
    return out;
}

std::vector<std::uint8_t> encode_indices(std::span<const std::uint32_t> indices, std::size_t vertex_count) {
    pin_codec_versions();
    std::vector<std::uint8_t> out(meshopt_encodeIndexBufferBound(indices.size(), vertex_count));
    out.resize(meshopt_encodeIndexBuffer(out.data(), out.size(), indices.data(), indices.size()));
    return out;
}

bool decode_vertices(std::span<const std::uint8_t> coded, std::size_t count, std::size_t stride,
                     std::vector<std::uint8_t>& out, std::string& why) {
    out.assign(count * stride, 0);
    const int rc = meshopt_decodeVertexBuffer(out.data(), count, stride, coded.data(), coded.size());
    if (rc != 0) why = decode_failure(rc);
    return rc == 0;
}

bool decode_indices(std::span<const std::uint8_t> coded, std::size_t count, std::vector<std::uint32_t>& out,
                    std::string& why) {
    out.assign(count, 0);
    const int rc = meshopt_decodeIndexBuffer(out.data(), count, 4, coded.data(), coded.size());
    if (rc != 0) why = decode_failure(rc);
    return rc == 0;
}

}  // namespace verve::vmesh
