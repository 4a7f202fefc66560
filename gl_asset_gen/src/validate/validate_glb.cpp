// The GLB container (glTF 2.0 section 4.4), checked byte by byte before anything reads it:
// tinygltf rejects a broken .glb with one message, this gives each fault its own code and offset.
#include <cstdio>
#include <cstring>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

constexpr std::uint32_t kMagic = 0x46546c67;  // "glTF"
constexpr std::uint32_t kJson = 0x4e4f534a;   // "JSON"
constexpr std::uint32_t kBin = 0x004e4942;    // "BIN\0"

std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);  // GLB is little-endian, like every target we build for
    return v;
}

std::string hex(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08x", v);
    return buf;
}

}  // namespace

GlbParts check_glb(const std::vector<std::uint8_t>& bytes, Issues& issues) {
    GlbParts parts;
    const std::uint64_t size = bytes.size();
    if (size < 12) {
        issues.at_offset("GLB_UNEXPECTED_END_OF_HEADER", size, "Unexpected end of header.");
        parts.fatal = true;
        return parts;
    }
    const std::uint32_t magic = u32_at(bytes, 0);
    if (magic != kMagic) {
        issues.at_offset("GLB_INVALID_MAGIC", 0, "Invalid GLB magic value (" + std::to_string(magic) + ").");
        parts.fatal = true;
        return parts;
    }
    const std::uint32_t version = u32_at(bytes, 4);
    if (version != 2) {
        issues.at_offset("GLB_INVALID_VERSION", 4, "Invalid GLB version value " + std::to_string(version) + ".");
        parts.fatal = true;
        return parts;
    }
    const std::uint64_t declared = u32_at(bytes, 8);
    if (declared <= 12) {
        issues.at_offset("GLB_LENGTH_TOO_SMALL", 8,
                         "Declared GLB length (" + std::to_string(declared) + ") is too small.");
    }
    // The chunks, read while both the declared length and the file last.
    std::uint64_t pos = 12;
    std::size_t chunk_index = 0, json_chunks = 0;
    bool json_nonempty = false;
    while (pos < declared && pos < size) {
        const std::uint64_t start = pos;
        if (size - pos < 8) {
            issues.at_offset("GLB_UNEXPECTED_END_OF_CHUNK_HEADER", size, "Unexpected end of chunk header.");
            parts.fatal = true;
            return parts;
        }
        const std::uint64_t length = u32_at(bytes, pos);
        const std::uint32_t type = u32_at(bytes, pos + 4);
        pos += 8;
        if (length % 4 != 0) {
            issues.at_offset("GLB_CHUNK_LENGTH_UNALIGNED", start,
                             "Length of " + hex(type) + " chunk is not aligned to 4-byte boundaries.");
        }
        if (pos + length > declared) {
            issues.at_offset(
                "GLB_CHUNK_TOO_BIG", start,
                "Chunk (" + hex(type) + ") length (" + std::to_string(length) + ") does not fit total GLB length.");
        }
        if (pos + length > size) {
            issues.at_offset("GLB_UNEXPECTED_END_OF_CHUNK_DATA", size, "Unexpected end of chunk data.");
            parts.fatal = true;
            return parts;
        }
        const auto* data = bytes.data() + pos;
        if (type == kJson) {
            if (json_chunks > 0) {
                issues.at_offset("GLB_DUPLICATE_CHUNK", start,
                                 "Chunk of type " + hex(type) + " has already been used.");
            }
            if (length == 0)
                issues.at_offset("GLB_EMPTY_CHUNK", start, "Chunk (" + hex(type) + ") cannot have zero length.");
            if (chunk_index == 0 || json_chunks > 0) {
                parts.json = std::string_view(reinterpret_cast<const char*>(data), length);
                json_nonempty = json_nonempty || length > 0;
            }
            ++json_chunks;
        } else if (type == kBin) {
            if (chunk_index == 0) {
                issues.at_offset("GLB_UNEXPECTED_FIRST_CHUNK", start,
                                 "First chunk must be of JSON type. Found " + hex(type) + " instead.");
            }
            if (parts.bin) {
                issues.at_offset("GLB_DUPLICATE_CHUNK", start,
                                 "Chunk of type " + hex(type) + " has already been used.");
            } else {
                if (chunk_index > 1)
                    issues.at_offset("GLB_UNEXPECTED_BIN_CHUNK", start, "BIN chunk must be the second chunk.");
                parts.bin = std::span<const std::uint8_t>(data, length);
            }
            if (length == 0) issues.at_offset("GLB_EMPTY_BIN_CHUNK", start, "Empty BIN chunk.");
        } else {
            if (chunk_index == 0) {
                issues.at_offset("GLB_UNEXPECTED_FIRST_CHUNK", start,
                                 "First chunk must be of JSON type. Found " + hex(type) + " instead.");
            }
            issues.at_offset("GLB_UNKNOWN_CHUNK_TYPE", start, "Unknown GLB chunk type: " + hex(type) + ".");
        }
        pos += length;
        ++chunk_index;
    }
    if (pos != declared) {
        issues.at_offset("GLB_LENGTH_MISMATCH", pos,
                         "Declared length (" + std::to_string(declared) + ") does not match GLB length (" +
                             std::to_string(pos) + ").");
    } else if (size > pos) {
        issues.at_offset("GLB_EXTRA_DATA", pos, "Extra data after the end of GLB stream.");
    }
    // A lone empty JSON chunk is reported as such; a duplicate one is parsed (and fails as JSON).
    if (json_chunks == 0 || (!json_nonempty && json_chunks == 1)) parts.fatal = true;
    return parts;
}

}  // namespace verve::gl_asset_gen::validation
