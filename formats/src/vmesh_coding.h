// meshoptimizer's vertex and index codecs applied to .vmesh streams (docs/formats/vmesh.md,
// "Compact geometry"). Private to formats/: the writer codes, the reader decodes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace verve::vmesh {

// meshopt_encodeVertexBuffer of `count` vertices of `stride` bytes (a multiple of 4, at most 256).
std::vector<std::uint8_t> encode_vertices(std::span<const std::uint8_t> plain, std::size_t count, std::size_t stride);
// meshopt_encodeIndexBuffer of a triangle list.
std::vector<std::uint8_t> encode_indices(std::span<const std::uint32_t> indices, std::size_t vertex_count);

// The decoders: false, with `why` set, when `coded` is not a valid coding of exactly that many
// vertices (or indices); never reads outside `coded` and never writes past `out`.
bool decode_vertices(std::span<const std::uint8_t> coded, std::size_t count, std::size_t stride,
                     std::vector<std::uint8_t>& out, std::string& why);
bool decode_indices(std::span<const std::uint8_t> coded, std::size_t count, std::vector<std::uint32_t>& out,
                    std::string& why);

}  // namespace verve::vmesh
