// .vmesh: compiled geometry, materials and GPU-ready textures for the verve.gl renderer.
// The byte layout is specified in docs/formats/vmesh.md; this header is its in-memory model.
//
// Everything is in world space after node baking. Vertex attributes are stored per submesh as
// tightly packed float32 streams (a WebGL2 runtime makes Float32Array views of them without
// copying); indices as u16 or u32; textures as RGBA8 mip chains (stored raw, or as PNG / WebP files
// of their first levels, the rest regenerated); morph deltas as a 2D atlas.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "verve/formats/container.h"
#include "verve/formats/error.h"
#include "verve/formats/shared_vector.h"

namespace verve::vmesh {

inline constexpr fmt::FourCC kMagic = fmt::fourcc("VMSH");
// 1.1 adds compact geometry (the VENC chunk: quantized, meshopt-coded streams) and compact
// texture encodings; 1.2 lets a texture record point at an earlier texture's data (shared texture
// data) and a submesh use an earlier submesh's stored streams and indices under its own position
// offset (shared geometry), and adds the coded morph atlas (MorphEncoding::Int16Meshopt; every
// reader that takes 1.2 files knows it, 1.1 readers did not all: docs/formats/vmesh.md, "Versions").
// read() reads 1.0 to 1.2; write() writes the lowest minor that holds the model: 1.2 where something
// is shared or the morph atlas is coded, else 1.1 (kMinorShared, kMinorCodedMorph, kMinorBase).
inline constexpr fmt::FormatVersion kVersion{1, 2};
inline constexpr std::uint16_t kMinorBase = 1;
inline constexpr std::uint16_t kMinorShared = 2;
inline constexpr std::uint16_t kMinorCodedMorph = 2;

// Shader-variant bits of a submesh (the seed's P9). `pbr` is always set; the others only where
// the submesh needs them, so the runtime builds the leanest program per submesh.
enum VariantBit : std::uint32_t {
    kVariantPbr = 1u << 0,
    kVariantNormalMap = 1u << 1,
    kVariantEmissive = 1u << 2,
    kVariantInstanced = 1u << 3,
    kVariantMorph = 1u << 4,
};
inline constexpr std::uint32_t kKnownVariantBits = 0x1f;
// Names in bit order: "pbr", "normal_map", "emissive", "instanced", "morph".
std::vector<std::string> variant_names(std::uint32_t bits);

enum class Attribute : std::uint32_t { Position, Normal, Tangent, Uv0, Uv1, Color, Count };
inline constexpr std::size_t kAttributeCount = static_cast<std::size_t>(Attribute::Count);
// float32 components per vertex: position 3, normal 3, tangent 4 (w = handedness +-1), uv 2, color 4.
inline constexpr std::array<std::uint32_t, kAttributeCount> kAttributeComponents{3, 3, 4, 2, 2, 4};
// "position", "normal", "tangent", "uv0", "uv1", "color".
std::string_view attribute_name(Attribute a);

// How one vertex stream is stored and uploaded (docs/formats/vmesh.md, "Compact geometry").
// Float32 is the 1.0 layout; the others are the normalized integer attributes WebGL2 takes as they
// are (vertexAttribPointer with normalized = true), dequantised by the submesh's transforms below.
enum class StreamFormat : std::uint32_t {
    Float32 = 0,  // any attribute: kAttributeComponents[a] x f32
    Unorm16 = 1,  // position: u16 x, y, z, 0 (8 bytes); uv: u16 u, v (4 bytes); color: u16 RGBA (8 bytes)
    Unorm8 = 2,   // color: u8 RGBA (4 bytes)
    Oct8 = 3,     // normal: s8 octahedral x, y, 0, 0 (4 bytes); tangent: s8 x, y, sign (+-127), 0 (4 bytes)
    Oct16 = 4,    // normal: s16 octahedral x, y (4 bytes); tangent: s16 x, y, sign (+-32767), 0 (8 bytes)
};
// "float32", "unorm16", "unorm8", "oct8", "oct16".
std::string_view stream_format_name(StreamFormat f);
// Bytes per vertex of attribute `a` stored as `f`, or 0 when `a` cannot take `f`.
std::uint32_t stream_stride(Attribute a, StreamFormat f);

// The storage of a submesh's streams. The default (every stream Float32, no coding) is the 1.0
// layout, and a file whose submeshes all have it carries no VENC chunk.
struct GeometryEncoding {
    std::array<StreamFormat, kAttributeCount> formats{};  // Float32 for absent streams
    // Significant bits of each quantized stream (for reports; not stored): e.g. 14 of a Unorm16 position.
    std::array<std::uint8_t, kAttributeCount> bits{};
    // Unorm16 position: p = position_offset + position_scale * (x, y, z) / 65535. One scale for all
    // three axes, so the transform is a uniform scale plus a translation that the runtime folds into
    // the model matrix without changing the normal matrix. Float32 positions: offset 0, scale 1.
    std::array<float, 3> position_offset{0, 0, 0};
    float position_scale = 1;
    // Unorm16 uv set k: (u, v) = (t[0], t[1]) + (t[2], t[3]) * (qu, qv) / 65535. Float32: {0, 0, 1, 1}.
    std::array<std::array<float, 4>, 2> uv_transform{{{0, 0, 1, 1}, {0, 0, 1, 1}}};
    bool meshopt = false;  // every stream and the indices coded with meshoptimizer's codecs in the file
    // The GPU bytes of each non-Float32 stream: vertex_count * stream_stride(a, format) bytes,
    // little-endian, exactly what the runtime uploads. Submesh::attributes then holds their
    // dequantised floats (read()) or the float source they were quantized from (the compiler).
    // read() gives a submesh that shares another's geometry the same buffers (fmt::SharedVector).
    std::array<fmt::SharedVector<std::uint8_t>, kAttributeCount> packed;

    bool is_plain() const;  // every stream Float32 and no coding: the 1.0 layout
};

enum class TextureSlot : std::uint32_t { Base, MetallicRoughness, Normal, Emissive, Occlusion, Count };
inline constexpr std::size_t kTextureSlotCount = static_cast<std::size_t>(TextureSlot::Count);
// "base", "metallic_roughness", "normal", "emissive", "occlusion".
std::string_view texture_slot_name(TextureSlot s);
inline constexpr std::int32_t kNoTexture = -1;  // the "missing map" sentinel

enum class IndexType : std::uint32_t { U16 = 2, U32 = 4 };
enum class AlphaMode : std::uint32_t { Opaque = 0, Mask = 1, Blend = 2 };

struct Node {
    std::string name;                 // for picking; may be empty
    std::array<float, 3> aabb_min{};  // world space, after baking, over all instances
    std::array<float, 3> aabb_max{};
    std::uint32_t first_submesh = 0;
    std::uint32_t submesh_count = 0;
    std::uint32_t first_instance = 0;  // into Mesh::instances
    std::uint32_t instance_count = 0;  // 0: drawn once, not instanced
};

struct Submesh {
    std::uint32_t node = 0;
    std::uint32_t material = 0;
    std::uint32_t variant_bits = kVariantPbr;
    std::uint32_t vertex_count = 0;
    // One stream per attribute, vertex_count * kAttributeComponents[a] floats; empty = absent.
    // Position is required; tangent is present exactly when the normal_map bit is set.
    // read(): a submesh that shares another's geometry (1.2) holds the same buffers as its source
    // (fmt::SharedVector: copies share until changed), but for positions under its own offset.
    std::array<fmt::SharedVector<float>, kAttributeCount> attributes;
    IndexType index_type = IndexType::U32;
    fmt::SharedVector<std::uint32_t> indices;  // triangle list, counter-clockwise front faces
    // Texture index per slot into Mesh::textures, or kNoTexture.
    std::array<std::int32_t, kTextureSlotCount> textures{kNoTexture, kNoTexture, kNoTexture, kNoTexture, kNoTexture};
    // Morph targets of this submesh: Mesh::morph.targets[first, first + count).
    std::uint32_t morph_first_target = 0;
    std::uint32_t morph_target_count = 0;
    // Atlas addressing (docs/formats/vmesh.md, "Morph atlas"): the delta k (0 position, 1 normal,
    // 2 tangent) of vertex v in target t is texel
    //   morph_base_texel + (t * vertex_count + v) * morph_texels_per_vertex + k.
    std::uint32_t morph_base_texel = 0;
    std::uint32_t morph_texels_per_vertex = 0;  // 2 (position, normal) or 3 (+ tangent); 0 without morphs
    GeometryEncoding geometry;                  // how the streams are stored; the default is float32, uncoded
    // read(): the earlier submesh whose stored streams and indices this one uses (a 1.2 file,
    // "Shared geometry"), else -1. write() ignores it and shares whenever the stored bytes allow.
    std::int32_t geometry_source = -1;
};

struct TextureTransform {        // KHR_texture_transform kept per slot, as a 2x3 affine matrix
    std::uint32_t texcoord = 0;  // 0: uv0, 1: uv1
    // uv' = (m[0] m[2] m[4]; m[1] m[3] m[5]) * (u, v, 1): column-major like GLSL mat3x2.
    std::array<float, 6> matrix{1, 0, 0, 1, 0, 0};
};

struct Material {
    std::array<float, 4> base_color_factor{1, 1, 1, 1};  // linear
    std::array<float, 3> emissive_factor{0, 0, 0};       // linear
    float emissive_strength = 1.0f;                      // KHR_materials_emissive_strength
    float metallic_factor = 1.0f;
    float roughness_factor = 1.0f;
    float normal_scale = 1.0f;
    float occlusion_strength = 1.0f;
    float alpha_cutoff = 0.5f;
    AlphaMode alpha_mode = AlphaMode::Opaque;
    bool double_sided = false;
    std::array<TextureTransform, kTextureSlotCount> slots{};
};

// How a texture's levels are stored (docs/formats/vmesh.md, "Texture encodings"). Rgba8 is raw
// texels (every level stored); Png and Webp store files the browser decodes with
// createImageBitmap, for the first `stored` levels, and the reader regenerates the rest with the
// mip filter of texture_mips.h.
enum class TextureEncoding : std::uint32_t { Rgba8 = 1, Png = 2, Webp = 3 };
// "rgba8", "png", "webp".
std::string_view texture_encoding_name(TextureEncoding e);

struct Sampler {                        // OpenGL ES enums, as WebGL2 takes them
    std::uint32_t mag_filter = 0x2601;  // GL_LINEAR
    std::uint32_t min_filter = 0x2703;  // GL_LINEAR_MIPMAP_LINEAR
    std::uint32_t wrap_s = 0x2901;      // GL_REPEAT
    std::uint32_t wrap_t = 0x2901;
};

struct Texture {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    TextureEncoding encoding = TextureEncoding::Rgba8;
    bool srgb = false;  // sample through an sRGB format (base colour, emissive)
    // A normal map: its mips are filtered as unit vectors (2c - 1) and renormalised. Never with srgb.
    bool unit_vectors = false;
    Sampler sampler;
    // Level i is max(1, width >> i) x max(1, height >> i) texels, 4 bytes each, rows top first:
    // the decoded texels of every level (read() fills them for every encoding). A model written by
    // a compiler may leave them empty for Png/Webp, whose `stored` files are what write() stores.
    // read(): a texture that shares another's data (1.2) holds the very same levels (no copy).
    fmt::SharedVector<std::vector<std::uint8_t>> mips;
    // Png/Webp: the encoded file of each stored level, levels [0, stored.size()); empty for Rgba8.
    fmt::SharedVector<std::vector<std::uint8_t>> stored;
    // Png/Webp: the number of levels (stored + regenerated), 1..max_mip_count; Rgba8: 0 (mips.size()).
    std::uint32_t level_count = 0;
    // read(): the earlier texture whose stored data this record shares (a 1.2 file), else -1.
    // write() ignores it: it shares the data of any two textures whose stored data are equal
    // (shared_texture_data), whatever this says.
    std::int32_t shares_data_of = -1;

    std::uint32_t mip_count() const {
        return encoding == TextureEncoding::Rgba8 ? static_cast<std::uint32_t>(mips.size()) : level_count;
    }
};

// Rgba16f and Rgba32f store the atlas texels raw; Int16Meshopt (1.2 and later) stores each delta
// component as a 16-bit code times a step of its target (vmesh_morph.h), the codes of each
// morphed submesh coded with meshoptimizer's vertex codec, and decodes to RGBA32F texels.
enum class MorphEncoding : std::uint32_t { Rgba16f = 1, Rgba32f = 2, Int16Meshopt = 3 };
// "rgba16f", "rgba32f", "int16-meshopt".
std::string_view morph_encoding_name(MorphEncoding e);

struct MorphTarget {
    std::string name;          // mesh.extras.targetNames, or empty
    float default_weight = 0;  // node.weights, else mesh.weights, else 0
    float max_error = 0;       // largest quantisation error of this target's deltas (model units)
};

struct MorphAtlas {
    std::uint32_t width = 0;  // texels; 0 when the mesh has no morph targets
    std::uint32_t height = 0;
    MorphEncoding encoding = MorphEncoding::Rgba16f;
    std::vector<MorphTarget> targets;
    // width * height texels of 4 components: 8 bytes each for Rgba16f, 16 (float32) for Rgba32f
    // and Int16Meshopt: what the runtime uploads (RGBA16F or RGBA32F). Int16Meshopt: the decoded
    // codes (code * step, A = 0), zero past the morphed submeshes' texels.
    std::vector<std::uint8_t> texels;
    // Int16Meshopt only (empty otherwise), what the file stores. Per target record: the steps of
    // its position, normal and tangent delta components (finite, >= 0).
    std::vector<std::array<float, 3>> steps;
    // The x, y, z codes of every texel of the morphed submeshes (texel i at 3 i), -32767..32767;
    // the morphed submeshes are packed back to back from texel 0 in submesh order.
    std::vector<std::int16_t> codes;
};

inline constexpr std::uint32_t kInstanceStride = 80;
enum InstanceFlag : std::uint32_t {
    kInstanceMirrored = 1u << 0,  // det(world) < 0: front faces are clockwise for this instance
};
struct Instance {
    std::array<float, 16> world{};  // column-major mat4, as glUniformMatrix4fv / WebGL take it
    std::uint32_t source_node = 0;  // glTF node index, for picking and reports
    std::uint32_t flags = 0;        // InstanceFlag bits
};

struct Provenance {
    std::string generator;           // e.g. "gl_asset_gen"
    std::string generator_version;   // e.g. "0.1.0"
    std::uint64_t options_hash = 0;  // hash of the options that change the output
};

struct Mesh {
    std::uint16_t minor_version = kVersion.minor;  // read(): the file's (0..2); write(): see kVersion
    Provenance provenance;
    std::vector<Node> nodes;
    std::vector<Submesh> submeshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    MorphAtlas morph;                 // empty when no submesh has morph targets
    std::vector<Instance> instances;  // empty when nothing is instanced
};

// Per texture, the first earlier texture whose stored data (size, mip count, encoding, content,
// stored files or raw levels) equal its own, so that write() stores them once; -1 for the others.
// Only the sampler may differ between the two.
std::vector<std::int32_t> shared_texture_data(const Mesh& mesh);

// Serialises `mesh`. Fails with BadValue/BadReference when the model breaks an invariant the
// reader enforces (so a writer can never produce a file its reader rejects).
fmt::Result<std::vector<std::uint8_t>> write(const Mesh& mesh);

// Parses and validates a whole .vmesh file: structure, checksums and every invariant of the spec
// (counts, ranges, index bounds, variant bits consistent with the texture slots, finite floats).
fmt::Result<Mesh> read(std::span<const std::uint8_t> file);

// Checks the invariants of the model (what read() checks after decoding).
fmt::Result<void> validate(const Mesh& mesh);

// The variant bits a submesh must have, derived from its slots and data (the seed's
// submeshVariant): pbr | normal_map if a normal map | emissive if an emissive map |
// instanced if its node has instances | morph if it has targets.
std::uint32_t derive_variant(const Mesh& mesh, const Submesh& submesh);

// Byte sizes of the fixed records, also listed in docs/formats/vmesh.md (a test checks both agree).
inline constexpr std::size_t kNodeRecordSize = 48;
inline constexpr std::size_t kSubmeshRecordSize = 128;
inline constexpr std::size_t kMaterialRecordSize = 224;
inline constexpr std::size_t kTextureRecordSize = 48;
inline constexpr std::size_t kMorphTargetRecordSize = 16;
inline constexpr std::size_t kProvenanceRecordSize = 32;
inline constexpr std::size_t kMorphHeaderSize = 16;
inline constexpr std::size_t kGeometryRecordSize = 128;  // VENC, one per submesh
inline constexpr std::uint32_t kMaxTextureSize = 16384;  // texture and atlas edge limit
// What read() decodes again for 1.2 sharing records, all records together. A sharing texture and a
// sharing submesh hold their source's buffers (no copy), except the float positions of a submesh
// under another position offset, which differ (12 bytes a vertex): a 256-byte record can ask for
// that of up to a whole submesh, so without a bound a small hostile file could ask for terabytes.
inline constexpr std::uint64_t kMaxSharedDecodedBytes = std::uint64_t(4) << 30;

}  // namespace verve::vmesh
