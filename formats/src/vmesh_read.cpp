// .vmesh reader: bytes -> validated model (docs/formats/vmesh.md). Every count, offset and size
// is checked before use; the layout must be exactly the canonical one the writer produces.
#include <bit>
#include <string>

#include "string_table.h"
#include "verve/formats/bytes.h"
#include "verve/formats/texture_codec.h"
#include "verve/formats/texture_mips.h"
#include "verve/formats/vmesh_geometry.h"
#include "vmesh_layout.h"
#include "vmesh_locate.h"
#include "vmesh_morph_data.h"
#include "vmesh_venc.h"

namespace verve::vmesh {

namespace {

using fmt::ErrorCode;
using fmt::make_error;

// Reads string references in file order and checks they tile the string table exactly.
class StringCursor {
  public:
    explicit StringCursor(const fmt::ChunkView& chunk) : chunk_(chunk) {}

    fmt::Result<std::string> next(fmt::ByteReader& r, std::uint64_t field_offset) {
        const std::uint32_t offset = r.u32();
        const std::uint32_t length = r.u32();
        if (offset != cursor_ || std::uint64_t{offset} + length > chunk_.payload.size())
            return make_error(ErrorCode::BadLayout, field_offset,
                              "string reference (" + std::to_string(offset) + ", " + std::to_string(length) +
                                  ") does not continue the string table at " + std::to_string(cursor_));
        const auto bytes = chunk_.payload.subspan(offset, length);
        if (!fmt::is_valid_utf8(bytes))
            return make_error(ErrorCode::BadValue, chunk_.offset + offset, "string is not valid UTF-8");
        cursor_ += length;
        return std::string(bytes.begin(), bytes.end());
    }

    fmt::Result<void> finish() const {
        if (cursor_ != chunk_.payload.size())
            return make_error(ErrorCode::BadLayout, chunk_.offset + cursor_, "string table has unreferenced bytes");
        return {};
    }

  private:
    const fmt::ChunkView& chunk_;
    std::uint32_t cursor_ = 0;
};

fmt::Result<void> expect_zero(std::uint32_t v, std::uint64_t offset, const char* what) {
    if (v != 0) return make_error(ErrorCode::BadValue, offset, std::string(what) + " is reserved and must be zero");
    return {};
}

fmt::Result<bool> read_bool(std::uint32_t v, std::uint64_t offset, const char* what) {
    if (v > 1) return make_error(ErrorCode::BadValue, offset, std::string(what) + " must be 0 or 1");
    return v == 1;
}

// Checks that the bytes of `blob` between the regions the layout assigns are zero.
struct Region {
    std::uint64_t begin, end;
};
fmt::Result<void> check_gaps_zero(const fmt::ChunkView& blob, std::vector<Region> regions) {
    std::uint64_t cursor = 0;
    for (const Region& r : regions) {
        for (std::uint64_t p = cursor; p < r.begin; ++p)
            if (blob.payload[p] != 0)
                return make_error(ErrorCode::BadLayout, blob.offset + p, "padding byte is not zero");
        cursor = r.end;
    }
    return {};
}

// A Png/Webp texture's data at `cursor` in TEXD (docs/formats/vmesh.md, "Texture encodings"): the
// level directory, then each stored file at the next 16-byte boundary. Decodes the stored levels
// and regenerates the others into `t.mips`; returns the end of the texture's data.
fmt::Result<std::uint64_t> read_encoded_levels(const fmt::ChunkView& texd, std::size_t index, Texture& t,
                                               std::uint32_t mip_count, std::uint32_t stored_levels,
                                               std::uint64_t cursor, std::uint32_t data_offset, std::uint32_t data_size,
                                               std::uint64_t range_field, std::vector<Region>& regions) {
    const std::string name = "texture " + std::to_string(index);
    const auto& payload = texd.payload;
    if (data_offset != cursor || cursor + 4ull * stored_levels > payload.size())
        return make_error(ErrorCode::BadLayout, range_field, name + ": level directory is not at the canonical place");
    regions.push_back({cursor, cursor + 4ull * stored_levels});
    fmt::ByteReader dir(payload.subspan(cursor, 4ull * stored_levels));
    std::uint64_t at = cursor + 4ull * stored_levels;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> files;
    for (std::uint32_t l = 0; l < stored_levels; ++l) {
        const std::uint32_t size = dir.u32();
        at = fmt::align16(at);
        if (size == 0 || at + size > payload.size())
            return make_error(
                ErrorCode::BadLayout, texd.offset + cursor + 4ull * l,
                name + " level " + std::to_string(l) + ": file of " + std::to_string(size) + " bytes runs past TEXD");
        files.emplace_back(at, size);
        regions.push_back({at, at + size});
        at += size;
    }
    if (data_size != at - cursor)
        return make_error(ErrorCode::BadLayout, range_field, name + ": data range is not the canonical one");
    const ImageFormat format = t.encoding == TextureEncoding::Png ? ImageFormat::Png : ImageFormat::Webp;
    const MipFilter filter = t.srgb ? MipFilter::Srgb : t.unit_vectors ? MipFilter::UnitVector : MipFilter::Linear;
    t.level_count = mip_count;
    for (std::uint32_t l = 0; l < mip_count; ++l) {
        const std::uint32_t w = std::max(1u, t.width >> l), h = std::max(1u, t.height >> l);
        if (l >= stored_levels) {  // regenerated from the level above
            t.mips.push_back(next_mip_level(t.mips.back(), std::max(1u, t.width >> (l - 1)),
                                            std::max(1u, t.height >> (l - 1)), filter));
            continue;
        }
        const auto [offset, size] = files[l];
        const auto file = payload.subspan(offset, size);
        t.stored.emplace_back(file.begin(), file.end());
        auto level = decode_level(format, file, w, h);
        if (!level)
            return make_error(ErrorCode::BadValue, texd.offset + offset + level.error().offset,
                              name + " level " + std::to_string(l) + " (TEXD, " +
                                  std::string(texture_encoding_name(t.encoding)) + " file at TEXD offset " +
                                  std::to_string(offset) + "): " + level.error().message);
        t.mips.push_back(std::move(*level));
    }
    return at;
}

// A 1.2 texture record `t` (index `index`, record at file offset `at`) whose data range is an
// earlier texture's (docs/formats/vmesh.md, "Shared texture data"): the first earlier texture with
// exactly this range, which must not share itself, and equal size, mip count, encoding, content
// and stored levels. `t` takes its levels (the same buffers, fmt::SharedVector); only the sampler differs.
using DataRange = std::pair<std::uint32_t, std::uint32_t>;  // a TEXR record's (data_offset, data_size)
fmt::Result<void> share_texture_data(const std::vector<Texture>& earlier, const std::vector<DataRange>& ranges,
                                     std::size_t index, Texture& t, std::uint32_t mip_count,
                                     std::uint32_t stored_levels, std::uint32_t data_offset, std::uint32_t data_size,
                                     std::uint64_t at) {
    const std::string name = "texture " + std::to_string(index);
    for (std::size_t j = 0; j < earlier.size(); ++j) {
        const Texture& e = earlier[j];
        if (e.shares_data_of >= 0 || ranges[j].first != data_offset) continue;
        const std::string of = name + " shares texture " + std::to_string(j) + "'s data";
        if (ranges[j].second != data_size)
            return make_error(ErrorCode::BadLayout, at + 40, of + " but not its data size");
        if (e.width != t.width || e.height != t.height)
            return make_error(ErrorCode::BadValue, at, of + " but not its size");
        if (e.mip_count() != mip_count) return make_error(ErrorCode::BadValue, at + 8, of + " but not its mip count");
        if (e.encoding != t.encoding) return make_error(ErrorCode::BadValue, at + 12, of + " but not its encoding");
        if (e.srgb != t.srgb || e.unit_vectors != t.unit_vectors)
            return make_error(ErrorCode::BadValue, at + 16, of + " but not its content");
        const std::uint32_t e_stored =
            e.encoding == TextureEncoding::Rgba8 ? 0 : static_cast<std::uint32_t>(e.stored.size());
        if (e_stored != stored_levels)
            return make_error(ErrorCode::BadValue, at + 44, of + " but not its stored levels");
        t.mips = e.mips;
        t.stored = e.stored;
        t.level_count = e.level_count;
        t.shares_data_of = static_cast<std::int32_t>(j);
        return {};
    }
    return make_error(ErrorCode::BadLayout, at + 36,
                      name + ": data range (" + std::to_string(data_offset) + ", " + std::to_string(data_size) +
                          ") neither continues TEXD nor is an earlier texture's");
}

// Whether a 1.2 submesh `s` that uses `src`'s stored geometry decodes positions of its own: unorm16
// positions under another position offset (float32 ones have offset 0, the same as the source's).
bool own_positions(const Submesh& s, const Submesh& src) {
    return s.geometry.formats[static_cast<std::size_t>(Attribute::Position)] != StreamFormat::Float32 &&
           s.geometry.position_offset != src.geometry.position_offset;
}

// `s` uses `src`'s stored geometry (checked to match, "Shared geometry"): it holds src's buffers
// (packed bytes, indices, decoded streams), no copy, but for its own positions (own_positions),
// decoded from the shared packed bytes.
void share_geometry(Submesh& s, const Submesh& src) {
    s.geometry.packed = src.geometry.packed;
    s.indices = src.indices;
    s.attributes = src.attributes;
    if (!own_positions(s, src)) return;
    s.attributes[static_cast<std::size_t>(Attribute::Position)].clear();
    dequantize_stream(s, Attribute::Position);
}

fmt::FormatError shared_bytes_error(std::uint64_t offset, const std::string& what) {
    return fmt::FormatError{ErrorCode::BadValue, offset,
                            what + ": the positions decoded again for submeshes that share geometry exceed " +
                                std::to_string(kMaxSharedDecodedBytes >> 30) + " GiB in all"};
}

}  // namespace

#define VERVE_TRY(expr)                               \
    do {                                              \
        if (auto r_ = (expr); !r_) return r_.error(); \
    } while (0)

fmt::Result<Mesh> read(std::span<const std::uint8_t> bytes) {
    auto parsed = fmt::parse_container(bytes, kMagic, kVersion.major);
    if (!parsed) return parsed.error();
    const fmt::ParsedContainer& file = *parsed;
    VERVE_TRY(fmt::check_chunk_rules(file, kRules, kVersion.minor));
    for (const auto& [a, b] : {std::pair{kTexr, kTexd}, std::pair{kMrph, kMrpd}})
        if ((file.find(a) == nullptr) != (file.find(b) == nullptr))
            return make_error(ErrorCode::MissingChunk, 8,
                              "chunks " + fmt::fourcc_string(a) + " and " + fmt::fourcc_string(b) + " come together");

    const fmt::ChunkView& prov_chunk = *file.find(kProv);
    const fmt::ChunkView& strs_chunk = *file.find(kStrs);
    const fmt::ChunkView& node_chunk = *file.find(kNode);
    const fmt::ChunkView& subm_chunk = *file.find(kSubm);
    const fmt::ChunkView& matl_chunk = *file.find(kMatl);
    const fmt::ChunkView& vtxd_chunk = *file.find(kVtxd);
    const fmt::ChunkView& indx_chunk = *file.find(kIndx);
    const fmt::ChunkView* texr_chunk = file.find(kTexr);
    const fmt::ChunkView* texd_chunk = file.find(kTexd);
    const fmt::ChunkView* mrph_chunk = file.find(kMrph);
    const fmt::ChunkView* mrpd_chunk = file.find(kMrpd);
    const fmt::ChunkView* inst_chunk = file.find(kInst);

    Mesh mesh;
    std::uint64_t shared_bytes = 0;  // what sharing records decode again (kMaxSharedDecodedBytes)
    mesh.minor_version = file.version.minor;
    StringCursor strings(strs_chunk);

    // PROV
    if (prov_chunk.payload.size() != kProvenanceRecordSize)
        return make_error(ErrorCode::BadLayout, prov_chunk.offset,
                          "PROV chunk must be " + std::to_string(kProvenanceRecordSize) + " bytes");
    {
        fmt::ByteReader r(prov_chunk.payload);
        auto gen = strings.next(r, prov_chunk.offset);
        if (!gen) return gen.error();
        auto ver = strings.next(r, prov_chunk.offset + 8);
        if (!ver) return ver.error();
        mesh.provenance.generator = std::move(*gen);
        mesh.provenance.generator_version = std::move(*ver);
        mesh.provenance.options_hash = r.u64();
        if (r.u64() != 0)
            return make_error(ErrorCode::BadValue, prov_chunk.offset + 24, "PROV reserved field is not zero");
    }

    // NODE
    auto node_count = fmt::record_count(node_chunk, kNodeRecordSize);
    if (!node_count) return node_count.error();
    {
        fmt::ByteReader r(node_chunk.payload);
        for (std::size_t i = 0; i < *node_count; ++i) {
            Node n;
            auto name = strings.next(r, node_chunk.offset + i * kNodeRecordSize);
            if (!name) return name.error();
            n.name = std::move(*name);
            n.aabb_min = r.f32s<3>();
            n.aabb_max = r.f32s<3>();
            n.first_submesh = r.u32();
            n.submesh_count = r.u32();
            n.first_instance = r.u32();
            n.instance_count = r.u32();
            mesh.nodes.push_back(std::move(n));
        }
    }

    // SUBM: records first, then the blobs they point into.
    auto submesh_count = fmt::record_count(subm_chunk, kSubmeshRecordSize);
    if (!submesh_count) return submesh_count.error();
    std::vector<std::array<std::uint32_t, kAttributeCount>> stored_attribute_offsets;
    std::vector<std::uint32_t> stored_index_offsets;
    std::vector<std::uint32_t> index_counts;
    {
        fmt::ByteReader r(subm_chunk.payload);
        for (std::size_t i = 0; i < *submesh_count; ++i) {
            const std::uint64_t at = subm_chunk.offset + i * kSubmeshRecordSize;
            Submesh s;
            s.node = r.u32();
            s.material = r.u32();
            s.variant_bits = r.u32();
            s.vertex_count = r.u32();
            const std::uint32_t index_size = r.u32();
            const std::uint32_t index_count = r.u32();
            stored_index_offsets.push_back(r.u32());
            s.morph_first_target = r.u32();
            s.morph_target_count = r.u32();
            s.morph_base_texel = r.u32();
            s.morph_texels_per_vertex = r.u32();
            for (auto& t : s.textures) t = r.i32();
            std::array<std::uint32_t, kAttributeCount> offsets{};
            for (auto& o : offsets) o = r.u32();
            // 1.2: geometry_source at +88 (0: own geometry, k + 1: submesh k's); padding before.
            const std::uint32_t source = r.u32();
            if (source != 0 && mesh.minor_version < kMinorShared)
                return make_error(ErrorCode::BadValue, at + 88, "submesh padding is reserved and must be zero");
            if (source != 0 && (source - 1 >= i || mesh.submeshes[source - 1].geometry_source >= 0))
                return make_error(ErrorCode::BadValue, at + 88,
                                  "submesh " + std::to_string(i) + ": geometry source " + std::to_string(source) +
                                      " is not an earlier submesh that stores its own geometry (1 + its index)");
            s.geometry_source = static_cast<std::int32_t>(source) - 1;
            for (std::size_t k = r.position() % kSubmeshRecordSize; k < kSubmeshRecordSize; k += 4)
                VERVE_TRY(expect_zero(r.u32(), at + k, "submesh padding"));
            if (index_size != 2 && index_size != 4)
                return make_error(ErrorCode::BadValue, at + 16,
                                  "index size " + std::to_string(index_size) + " is neither 2 nor 4");
            s.index_type = static_cast<IndexType>(index_size);
            index_counts.push_back(index_count);
            stored_attribute_offsets.push_back(offsets);
            mesh.submeshes.push_back(std::move(s));
        }
    }
    // VENC (1.1): how each submesh stores its streams; without it every stream is plain float32.
    std::vector<GeometryRecord> geometry(mesh.submeshes.size());
    if (const fmt::ChunkView* venc_chunk = file.find(kVenc)) {
        if (mesh.minor_version == 0)
            return make_error(ErrorCode::BadLayout, venc_chunk->offset, "VENC chunk in a version 1.0 file");
        auto count = fmt::record_count(*venc_chunk, kGeometryRecordSize);
        if (!count) return count.error();
        if (*count != mesh.submeshes.size())
            return make_error(ErrorCode::BadLayout, venc_chunk->offset,
                              "VENC has " + std::to_string(*count) + " records for " +
                                  std::to_string(mesh.submeshes.size()) + " submeshes");
        fmt::ByteReader r(venc_chunk->payload);
        bool compact = false;
        for (std::size_t i = 0; i < *count; ++i) {
            std::array<bool, kAttributeCount> present{};
            for (std::size_t a = 0; a < kAttributeCount; ++a) present[a] = stored_attribute_offsets[i][a] != kAbsent;
            auto record = read_geometry_record(r, venc_chunk->offset + i * kGeometryRecordSize, i, present);
            if (!record) return record.error();
            geometry[i] = std::move(*record);
            compact = compact || !geometry[i].encoding.is_plain();
        }
        if (!compact)
            return make_error(ErrorCode::BadLayout, venc_chunk->offset,
                              "VENC is present but every submesh is plain float32 (the chunk is left out then)");
        // A sharing submesh's record equals its source's but for position_offset.
        for (std::size_t i = 0; i < *count; ++i) {
            const std::int32_t src = mesh.submeshes[i].geometry_source;
            if (src < 0) continue;
            const auto mine = venc_chunk->payload.subspan(i * kGeometryRecordSize, kGeometryRecordSize);
            const auto theirs =
                venc_chunk->payload.subspan(static_cast<std::size_t>(src) * kGeometryRecordSize, kGeometryRecordSize);
            for (std::size_t k = 0; k < kGeometryRecordSize; ++k)
                if ((k < kPositionOffsetField || k >= kPositionOffsetField + 12) && mine[k] != theirs[k])
                    return make_error(ErrorCode::BadValue, venc_chunk->offset + i * kGeometryRecordSize + (k & ~3u),
                                      "submesh " + std::to_string(i) + " (VENC) shares submesh " + std::to_string(src) +
                                          "'s geometry but its record differs beyond position_offset");
        }
    }
    // A sharing submesh has its source's vertex and index counts and index size.
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        const Submesh& s = mesh.submeshes[i];
        if (s.geometry_source < 0) continue;
        const auto src = static_cast<std::size_t>(s.geometry_source);
        const std::uint64_t at = subm_chunk.offset + i * kSubmeshRecordSize;
        const std::string of =
            "submesh " + std::to_string(i) + " shares submesh " + std::to_string(src) + "'s geometry";
        if (s.vertex_count != mesh.submeshes[src].vertex_count)
            return make_error(ErrorCode::BadValue, at + 12, of + " but not its vertex count");
        if (s.index_type != mesh.submeshes[src].index_type)
            return make_error(ErrorCode::BadValue, at + 16, of + " but not its index size");
        if (index_counts[i] != index_counts[src])
            return make_error(ErrorCode::BadValue, at + 20, of + " but not its index count");
    }
    std::vector<SubmeshShape> shapes;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        SubmeshShape shape;
        for (std::size_t a = 0; a < kAttributeCount; ++a) {
            shape.present[a] = stored_attribute_offsets[i][a] != kAbsent;
            if (shape.present[a])
                shape.stream_bytes[a] = stored_stream_bytes(geometry[i], Attribute(a), mesh.submeshes[i].vertex_count);
        }
        shape.index_bytes =
            stored_index_bytes(geometry[i], index_counts[i], static_cast<std::uint32_t>(mesh.submeshes[i].index_type));
        shape.geometry_source = mesh.submeshes[i].geometry_source;
        shapes.push_back(shape);
    }
    const BlobLayout blobs = layout_blobs(shapes);
    if (blobs.vertex_bytes != vtxd_chunk.payload.size())
        return make_error(ErrorCode::BadLayout, vtxd_chunk.offset,
                          "VTXD is " + std::to_string(vtxd_chunk.payload.size()) + " bytes, the submeshes need " +
                              std::to_string(blobs.vertex_bytes));
    if (blobs.index_bytes != indx_chunk.payload.size())
        return make_error(ErrorCode::BadLayout, indx_chunk.offset,
                          "INDX is " + std::to_string(indx_chunk.payload.size()) + " bytes, the submeshes need " +
                              std::to_string(blobs.index_bytes));
    std::vector<Region> vertex_regions, index_regions;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        Submesh& s = mesh.submeshes[i];
        const std::uint64_t at = subm_chunk.offset + i * kSubmeshRecordSize;
        s.geometry = geometry[i].encoding;  // packed bytes follow from the streams
        for (std::size_t a = 0; a < kAttributeCount; ++a) {
            const std::uint32_t off = stored_attribute_offsets[i][a];
            if (off != blobs.attribute_offsets[i][a])
                return make_error(ErrorCode::BadLayout, at + 64 + 4 * a,
                                  "submesh " + std::to_string(i) + ": " + std::string(attribute_name(Attribute(a))) +
                                      " stream offset is not the canonical one");
            if (off == kAbsent || s.geometry_source >= 0) continue;
            const std::uint64_t n = shapes[i].stream_bytes[a];
            VERVE_TRY(load_stream(s, i, Attribute(a), geometry[i], vtxd_chunk.payload.subspan(off, n),
                                  vtxd_chunk.offset + off));
            if (s.geometry_source < 0) vertex_regions.push_back({off, off + n});
        }
        if (stored_index_offsets[i] != blobs.index_offsets[i])
            return make_error(ErrorCode::BadLayout, at + 24,
                              "submesh " + std::to_string(i) + ": index offset is not the canonical one");
        if (s.geometry_source >= 0) {  // decoded once, with the source (its bytes are the source's)
            const Submesh& src = mesh.submeshes[static_cast<std::size_t>(s.geometry_source)];
            if (own_positions(s, src) &&
                (shared_bytes += std::uint64_t{s.vertex_count} * 3 * sizeof(float)) > kMaxSharedDecodedBytes)
                return shared_bytes_error(at + 88, "submesh " + std::to_string(i));
            share_geometry(s, src);
            continue;
        }
        const std::uint64_t off = blobs.index_offsets[i];
        const std::uint64_t size = shapes[i].index_bytes;
        VERVE_TRY(load_indices(s, i, geometry[i], index_counts[i], indx_chunk.payload.subspan(off, size),
                               indx_chunk.offset + off));
        index_regions.push_back({off, off + size});
        dequantize_geometry(s);
    }
    VERVE_TRY(check_gaps_zero(vtxd_chunk, vertex_regions));
    VERVE_TRY(check_gaps_zero(indx_chunk, index_regions));

    // MATL
    auto material_count = fmt::record_count(matl_chunk, kMaterialRecordSize);
    if (!material_count) return material_count.error();
    {
        fmt::ByteReader r(matl_chunk.payload);
        for (std::size_t i = 0; i < *material_count; ++i) {
            const std::uint64_t at = matl_chunk.offset + i * kMaterialRecordSize;
            Material m;
            m.base_color_factor = r.f32s<4>();
            m.emissive_factor = r.f32s<3>();
            m.emissive_strength = r.f32();
            m.metallic_factor = r.f32();
            m.roughness_factor = r.f32();
            m.normal_scale = r.f32();
            m.occlusion_strength = r.f32();
            m.alpha_cutoff = r.f32();
            m.alpha_mode = static_cast<AlphaMode>(r.u32());
            auto ds = read_bool(r.u32(), at + 56, "double_sided");
            if (!ds) return ds.error();
            m.double_sided = *ds;
            VERVE_TRY(expect_zero(r.u32(), at + 60, "material padding"));
            for (std::size_t t = 0; t < kTextureSlotCount; ++t) {
                m.slots[t].texcoord = r.u32();
                m.slots[t].matrix = r.f32s<6>();
                VERVE_TRY(expect_zero(r.u32(), at + 64 + 32 * t + 28, "texture slot padding"));
            }
            mesh.materials.push_back(m);
        }
    }

    // TEXR + TEXD
    if (texr_chunk) {
        auto texture_count = fmt::record_count(*texr_chunk, kTextureRecordSize);
        if (!texture_count) return texture_count.error();
        if (*texture_count == 0)
            return make_error(ErrorCode::BadLayout, texr_chunk->offset, "TEXR is present but empty");
        fmt::ByteReader r(texr_chunk->payload);
        std::uint64_t cursor = 0;
        std::vector<Region> regions;
        std::vector<DataRange> ranges;
        for (std::size_t i = 0; i < *texture_count; ++i) {
            const std::uint64_t at = texr_chunk->offset + i * kTextureRecordSize;
            Texture t;
            t.width = r.u32();
            t.height = r.u32();
            const std::uint32_t mip_count = r.u32();
            t.encoding = static_cast<TextureEncoding>(r.u32());
            const std::uint32_t content = r.u32();
            if (content > (mesh.minor_version == 0 ? 1u : 2u))
                return make_error(ErrorCode::BadValue, at + 16,
                                  "texture content must be 0 (linear), 1 (sRGB) or 2 (unit vectors)");
            t.srgb = content == 1;
            t.unit_vectors = content == 2;
            t.sampler.mag_filter = r.u32();
            t.sampler.min_filter = r.u32();
            t.sampler.wrap_s = r.u32();
            t.sampler.wrap_t = r.u32();
            const std::uint32_t data_offset = r.u32();
            const std::uint32_t data_size = r.u32();
            const std::uint32_t stored_levels = r.u32();
            ranges.emplace_back(data_offset, data_size);  // checked below before the next record reads it
            if (t.width == 0 || t.height == 0 || t.width > kMaxTextureSize || t.height > kMaxTextureSize ||
                mip_count == 0 || mip_count > 15)
                return make_error(ErrorCode::BadValue, at,
                                  "texture " + std::to_string(i) + " has size " + std::to_string(t.width) + "x" +
                                      std::to_string(t.height) + " with " + std::to_string(mip_count) + " mips");
            // 1.2: a record whose data range is not the next one may share an earlier texture's data.
            if (data_offset != fmt::align16(cursor) && mesh.minor_version >= kMinorShared) {
                auto shared = share_texture_data(mesh.textures, ranges, i, t, mip_count, stored_levels, data_offset,
                                                 data_size, at);
                if (!shared) return shared.error();
                mesh.textures.push_back(std::move(t));
                continue;
            }
            cursor = fmt::align16(cursor);
            if (t.encoding != TextureEncoding::Rgba8) {
                if (mesh.minor_version == 0 ||
                    (t.encoding != TextureEncoding::Png && t.encoding != TextureEncoding::Webp))
                    return make_error(ErrorCode::BadValue, at + 12,
                                      "texture " + std::to_string(i) + ": unknown encoding for this version");
                if (stored_levels == 0 || stored_levels > mip_count)
                    return make_error(ErrorCode::BadValue, at + 44,
                                      "texture " + std::to_string(i) + ": stored level count is outside 1..mip_count");
                auto decoded = read_encoded_levels(*texd_chunk, i, t, mip_count, stored_levels, cursor, data_offset,
                                                   data_size, at + 36, regions);
                if (!decoded) return decoded.error();
                cursor = *decoded;
                mesh.textures.push_back(std::move(t));
                continue;
            }
            VERVE_TRY(expect_zero(stored_levels, at + 44, "texture padding"));
            std::vector<std::uint64_t> mip_offsets;
            const std::uint64_t end = layout_mips(cursor, t.width, t.height, mip_count, &mip_offsets);
            if (data_offset != cursor || data_size != end - cursor)
                return make_error(ErrorCode::BadLayout, at + 36,
                                  "texture " + std::to_string(i) + ": data range is not the canonical one");
            if (end > texd_chunk->payload.size())
                return make_error(ErrorCode::BadLayout, at + 36,
                                  "texture " + std::to_string(i) + ": data run past TEXD");
            for (std::uint32_t l = 0; l < mip_count; ++l) {
                const std::uint64_t w = std::max(1u, t.width >> l), h = std::max(1u, t.height >> l);
                const auto level = texd_chunk->payload.subspan(mip_offsets[l], w * h * 4);
                t.mips.emplace_back(level.begin(), level.end());
                regions.push_back({mip_offsets[l], mip_offsets[l] + w * h * 4});
            }
            cursor = end;
            mesh.textures.push_back(std::move(t));
        }
        if (cursor != texd_chunk->payload.size())
            return make_error(ErrorCode::BadLayout, texd_chunk->offset, "TEXD has bytes no texture uses");
        VERVE_TRY(check_gaps_zero(*texd_chunk, regions));
    }

    // MRPH + MRPD
    if (mrph_chunk) {
        if (mrph_chunk->payload.size() < kMorphHeaderSize ||
            (mrph_chunk->payload.size() - kMorphHeaderSize) % kMorphTargetRecordSize != 0)
            return make_error(ErrorCode::BadLayout, mrph_chunk->offset, "MRPH size is not a header plus whole targets");
        fmt::ByteReader r(mrph_chunk->payload);
        mesh.morph.width = r.u32();
        mesh.morph.height = r.u32();
        mesh.morph.encoding = static_cast<MorphEncoding>(r.u32());
        const std::uint32_t target_count = r.u32();
        if (target_count == 0 ||
            target_count != (mrph_chunk->payload.size() - kMorphHeaderSize) / kMorphTargetRecordSize)
            return make_error(ErrorCode::BadLayout, mrph_chunk->offset + 12,
                              "MRPH target count does not match its size");
        for (std::uint32_t t = 0; t < target_count; ++t) {
            MorphTarget target;
            auto name = strings.next(r, mrph_chunk->offset + kMorphHeaderSize + t * kMorphTargetRecordSize);
            if (!name) return name.error();
            target.name = std::move(*name);
            target.default_weight = r.f32();
            target.max_error = r.f32();
            mesh.morph.targets.push_back(std::move(target));
        }
        if (mesh.morph.width > kMaxTextureSize || mesh.morph.height > kMaxTextureSize)
            return make_error(ErrorCode::BadValue, mrph_chunk->offset,
                              "morph atlas is larger than " + std::to_string(kMaxTextureSize));
        VERVE_TRY(load_morph_data(mesh, *mrpd_chunk, mrph_chunk->offset));
    }
    VERVE_TRY(strings.finish());

    // INST
    if (inst_chunk) {
        auto count = fmt::record_count(*inst_chunk, kInstanceStride);
        if (!count) return count.error();
        if (*count == 0) return make_error(ErrorCode::BadLayout, inst_chunk->offset, "INST is present but empty");
        fmt::ByteReader r(inst_chunk->payload);
        for (std::size_t i = 0; i < *count; ++i) {
            const std::uint64_t at = inst_chunk->offset + i * kInstanceStride;
            Instance k;
            k.world = r.f32s<16>();
            k.source_node = r.u32();
            k.flags = r.u32();
            VERVE_TRY(expect_zero(r.u32(), at + 72, "instance padding"));
            VERVE_TRY(expect_zero(r.u32(), at + 76, "instance padding"));
            mesh.instances.push_back(k);
        }
    }

    // Semantic invariants, with errors located at the offending record.
    const Locator locate = [&](Table table, std::size_t index) -> std::uint64_t {
        switch (table) {
            case Table::Node: return node_chunk.offset + index * kNodeRecordSize;
            case Table::Submesh: return subm_chunk.offset + index * kSubmeshRecordSize;
            case Table::Material: return matl_chunk.offset + index * kMaterialRecordSize;
            case Table::Texture: return texr_chunk ? texr_chunk->offset + index * kTextureRecordSize : 0;
            case Table::Morph: return mrph_chunk ? mrph_chunk->offset : 0;
            case Table::MorphTarget:
                return mrph_chunk ? mrph_chunk->offset + kMorphHeaderSize + index * kMorphTargetRecordSize : 0;
            case Table::MorphData: return mrpd_chunk ? mrpd_chunk->offset + index : 0;
            case Table::Instance: return inst_chunk ? inst_chunk->offset + index * kInstanceStride : 0;
        }
        return 0;
    };
    VERVE_TRY(validate(mesh, locate));
    return mesh;
}

}  // namespace verve::vmesh
