// The peak-memory estimate (see memory_estimate.h for the model).
#include "verve/gl_asset_gen/load/memory_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "verve/formats/texture_codec.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/textures/textures.h"

namespace verve::gl_asset_gen {
namespace {

// Images (measured 2026-12-23 on a 16384^2 PNG: 1.06 GB peak at the defaults, about 4 bytes a
// texel). Per texel of the source: its decoded RGBA8 (direct decoders), or OpenImageIO's float
// RGBA and its copy (16-bit PNG, CMYK JPEG). Per texel of the stored texture (after
// --max-texture-size): with --report or --texture-encoding raw its level 0, the float level 1
// (a quarter of 16 bytes), the 8-bit chain, the encoder's buffers and the decoded levels measured.
constexpr std::uint64_t kBytesPerSourceTexel8 = 4;
constexpr std::uint64_t kBytesPerSourceTexelFloat = 32;
constexpr std::uint64_t kBytesPerStoredTexel = 20;
constexpr std::uint64_t kVertexBytes = 72;  // position 3, normal 3, tangent 4, uv0 2, uv1 2, colour 4 floats
constexpr std::uint64_t kWorkingCopies = 3;
constexpr std::uint64_t kPlacedCopies = 2;

std::uint32_t be32(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}
std::uint32_t be16(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 8) | p[1];
}

// Saturating arithmetic: a hostile count must not wrap the estimate round to something small.
std::uint64_t mul(std::uint64_t a, std::uint64_t b) {
    if (a != 0 && b > UINT64_MAX / a) return UINT64_MAX;
    return a * b;
}
std::uint64_t add(std::uint64_t a, std::uint64_t b) {
    return b > UINT64_MAX - a ? UINT64_MAX : a + b;
}

std::uint64_t accessor_count(const tinygltf::Model& m, int index) {
    if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) return 0;
    return m.accessors[static_cast<std::size_t>(index)].count;
}

std::uint64_t accessor_float_bytes(const tinygltf::Model& m, int index) {
    if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) return 0;
    const auto& a = m.accessors[static_cast<std::size_t>(index)];
    return mul(mul(a.count, std::max<std::uint32_t>(type_components(a.type), 1)), 4);
}

}  // namespace

namespace {

struct ImageHeader {
    std::uint32_t width = 0, height = 0;
    bool float_decoded = false;  // decoded through OpenImageIO's float RGBA (16-bit PNG, CMYK JPEG)
};

std::optional<ImageHeader> image_header(std::span<const std::uint8_t> b) {
    // PNG: the signature, then IHDR's length and type, then width and height (big-endian).
    if (b.size() >= 24 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0 &&
        std::memcmp(b.data() + 12, "IHDR", 4) == 0) {
        return ImageHeader{be32(b.data() + 16), be32(b.data() + 20), b.size() > 24 && b[24] > 8};
    }
    // JPEG: walk the marker segments to the first start-of-frame (SOF0..SOF15 except DHT C4,
    // JPG C8 and DAC CC), whose payload holds precision, height, width.
    if (b.size() >= 4 && b[0] == 0xff && b[1] == 0xd8) {
        std::size_t at = 2;
        while (at + 4 <= b.size()) {
            if (b[at] != 0xff) return std::nullopt;
            const std::uint8_t marker = b[at + 1];
            if (marker == 0xff) {  // fill byte
                ++at;
                continue;
            }
            if (marker == 0xd8 || (marker >= 0xd0 && marker <= 0xd7) || marker == 0x01) {  // no length
                at += 2;
                continue;
            }
            const std::uint32_t length = be16(b.data() + at + 2);
            if (length < 2) return std::nullopt;
            const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
            if (sof) {
                if (at + 10 > b.size()) return std::nullopt;
                return ImageHeader{be16(b.data() + at + 7), be16(b.data() + at + 5), b[at + 9] == 4};
            }
            if (marker == 0xda || marker == 0xd9) return std::nullopt;  // scan data before any frame header
            at += 2 + length;
        }
    }
    std::uint32_t w = 0, h = 0;
    if (vmesh::webp_file_size(b, w, h)) return ImageHeader{w, h, false};
    return std::nullopt;
}

}  // namespace

std::optional<std::pair<std::uint32_t, std::uint32_t>> image_dimensions(std::span<const std::uint8_t> b) {
    const auto header = image_header(b);
    if (!header) return std::nullopt;
    return std::make_pair(header->width, header->height);
}

MemoryEstimate estimate_memory(const Document& doc, std::uint64_t input_bytes, std::uint32_t max_texture_size) {
    const auto& m = doc.model;
    MemoryEstimate e;
    e.loaded = mul(input_bytes, 2);
    for (const auto& b : m.buffers) e.loaded = add(e.loaded, b.data.size());
    for (const auto& bytes : doc.image_bytes) e.loaded = add(e.loaded, bytes.size());

    for (const auto& t : m.textures) {
        const int source = texture_image(m, t);  // EXT_texture_webp's source where there is one
        if (source < 0 || static_cast<std::size_t>(source) >= doc.image_bytes.size()) continue;
        const auto& bytes = doc.image_bytes[static_cast<std::size_t>(source)];
        if (const auto h = image_header(bytes)) {
            const std::uint64_t texels = mul(h->width, h->height);
            std::uint64_t stored = texels;
            const std::uint32_t edge = std::max(h->width, h->height);
            if (max_texture_size != 0 && edge > max_texture_size) {  // textures.cpp's downscale, rounded up
                const double s = static_cast<double>(max_texture_size) / edge;
                stored = static_cast<std::uint64_t>(std::ceil(h->width * s) + 1) *
                         static_cast<std::uint64_t>(std::ceil(h->height * s) + 1);
            }
            e.images = add(e.images, mul(texels, h->float_decoded ? kBytesPerSourceTexelFloat : kBytesPerSourceTexel8));
            e.images = add(e.images, mul(stored, kBytesPerStoredTexel));
        }
    }

    std::vector<std::uint64_t> uses(m.meshes.size(), 0);
    for (const auto& n : m.nodes) {
        if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < uses.size()) ++uses[static_cast<std::size_t>(n.mesh)];
    }
    for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
        for (const auto& p : m.meshes[mi].primitives) {
            const auto pos = p.attributes.find("POSITION");
            std::uint64_t vertices = pos == p.attributes.end() ? 0 : accessor_count(m, pos->second);
            const std::uint64_t indices = p.indices >= 0 ? accessor_count(m, p.indices) : vertices;
            if (p.attributes.count("NORMAL") == 0) vertices = std::max(vertices, indices);  // flat normals unweld
            std::uint64_t attribute_bytes = 0, target_bytes = 0;
            for (const auto& [name, acc] : p.attributes)
                attribute_bytes = add(attribute_bytes, accessor_float_bytes(m, acc));
            for (const auto& target : p.targets) {
                for (const auto& [name, acc] : target) target_bytes = add(target_bytes, accessor_float_bytes(m, acc));
            }
            const std::uint64_t stream_bytes = std::max(mul(vertices, kVertexBytes), attribute_bytes);
            const std::uint64_t local = add(add(stream_bytes, target_bytes), mul(indices, 4));
            const std::uint64_t placed = add(mul(vertices, kVertexBytes), mul(indices, 4));
            e.geometry = add(e.geometry, mul(local, kWorkingCopies));
            e.geometry = add(e.geometry, mul(mul(placed, kPlacedCopies), std::max<std::uint64_t>(uses[mi], 1)));
        }
    }
    return e;
}

std::string describe(const MemoryEstimate& e) {
    return std::to_string(e.total()) + " bytes (loaded " + std::to_string(e.loaded) + " + decoded images " +
           std::to_string(e.images) + " + geometry " + std::to_string(e.geometry) + ")";
}

}  // namespace verve::gl_asset_gen
