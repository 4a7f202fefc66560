// .vmesh writer: the model -> canonical bytes (docs/formats/vmesh.md).
#include <algorithm>
#include <bit>
#include <limits>
#include <unordered_map>

#include "string_table.h"
#include "verve/formats/bytes.h"
#include "vmesh_layout.h"
#include "vmesh_locate.h"
#include "vmesh_morph_data.h"
#include "vmesh_venc.h"

namespace verve::vmesh {

namespace {

void put_string(fmt::ByteWriter& w, fmt::StringTableWriter& strings, const std::string& s) {
    const fmt::StringRef ref = strings.add(s);
    w.u32(ref.offset);
    w.u32(ref.length);
}

std::vector<SubmeshShape> shapes_of(const std::vector<StoredSubmesh>& stored) {
    std::vector<SubmeshShape> shapes;
    for (const StoredSubmesh& s : stored) {
        SubmeshShape shape;
        for (std::size_t a = 0; a < kAttributeCount; ++a) {
            shape.present[a] = !s.streams[a].empty();
            shape.stream_bytes[a] = s.streams[a].size();
        }
        shape.index_bytes = s.indices.size();
        shapes.push_back(shape);
    }
    return shapes;
}

// A content hash of several byte ranges and numbers: one xxh64 per range, folded with its length.
class ContentHash {
  public:
    ContentHash& add(std::uint64_t v) {
        h_ = (h_ ^ v) * 0x100000001b3ull;
        return *this;
    }
    ContentHash& add(std::span<const std::uint8_t> bytes) { return add(bytes.size()).add(fmt::checksum(bytes)); }
    std::uint64_t value() const { return h_; }

  private:
    std::uint64_t h_ = 0xcbf29ce484222325ull;
};

// Per item, the first earlier item that is not itself sharing and whose data `same` says are equal,
// else -1: a linear pass over a hash map of each hash's owners (`hash` of items with equal data
// equal), each candidate then compared exactly. The same answer as comparing with every earlier
// owner, in O(n) hashing plus the exact compares of the matches.
template <class Hash, class Same>
std::vector<std::int32_t> first_equal_owner(std::size_t n, Hash hash, Same same) {
    std::vector<std::int32_t> sources(n, -1);
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> owners;
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::size_t>& candidates = owners[hash(i)];
        for (std::size_t j : candidates) {
            if (!same(j, i)) continue;
            sources[i] = static_cast<std::int32_t>(j);
            break;
        }
        if (sources[i] < 0) candidates.push_back(i);
    }
    return sources;
}

// The bytes of a VENC record that a submesh sharing geometry must match: all but position_offset.
std::array<std::span<const std::uint8_t>, 2> record_without_offset(const std::vector<std::uint8_t>& record) {
    const std::span<const std::uint8_t> r(record);
    return {r.first(kPositionOffsetField), r.subspan(kPositionOffsetField + 12)};
}

// Per submesh, the first earlier submesh (not itself sharing) with the same vertex and index
// counts, index size, stored streams and indices, and VENC record but for the position offset:
// the same codes under another translation (docs/formats/vmesh.md, "Shared geometry"); else -1.
std::vector<std::int32_t> shared_geometry(const std::vector<Submesh>& submeshes,
                                          const std::vector<StoredSubmesh>& stored,
                                          const std::vector<std::vector<std::uint8_t>>& records) {
    const auto hash = [&](std::size_t i) {
        const Submesh& s = submeshes[i];
        ContentHash h;
        h.add(s.vertex_count).add(static_cast<std::uint64_t>(s.index_type)).add(s.indices.size());
        for (const auto part : record_without_offset(records[i])) h.add(part);
        h.add(stored[i].indices);
        for (const auto& stream : stored[i].streams) h.add(stream);
        return h.value();
    };
    const auto same = [&](std::size_t j, std::size_t i) {
        const Submesh &a = submeshes[j], &b = submeshes[i];
        const auto ra = record_without_offset(records[j]), rb = record_without_offset(records[i]);
        const auto equal = [](std::span<const std::uint8_t> x, std::span<const std::uint8_t> y) {
            return std::equal(x.begin(), x.end(), y.begin(), y.end());
        };
        return a.vertex_count == b.vertex_count && a.index_type == b.index_type &&
               a.indices.size() == b.indices.size() && equal(ra[0], rb[0]) && equal(ra[1], rb[1]) &&
               stored[j].indices == stored[i].indices && stored[j].streams == stored[i].streams;
    };
    return first_equal_owner(submeshes.size(), hash, same);
}

bool same_texture_data(const Texture& a, const Texture& b) {
    if (a.width != b.width || a.height != b.height || a.encoding != b.encoding || a.srgb != b.srgb ||
        a.unit_vectors != b.unit_vectors || a.mip_count() != b.mip_count())
        return false;
    return a.encoding == TextureEncoding::Rgba8 ? a.mips == b.mips : a.stored == b.stored;
}

}  // namespace

std::vector<std::int32_t> shared_texture_data(const Mesh& mesh) {
    const auto hash = [&](std::size_t i) {
        const Texture& t = mesh.textures[i];
        ContentHash h;
        h.add(t.width).add(t.height).add(static_cast<std::uint64_t>(t.encoding)).add(t.srgb).add(t.unit_vectors);
        h.add(t.mip_count());
        for (const auto& level : t.encoding == TextureEncoding::Rgba8 ? t.mips : t.stored) h.add(level);
        return h.value();
    };
    const auto same = [&](std::size_t j, std::size_t i) {
        return same_texture_data(mesh.textures[j], mesh.textures[i]);
    };
    return first_equal_owner(mesh.textures.size(), hash, same);
}

fmt::Result<std::vector<std::uint8_t>> write(const Mesh& mesh) {
    if (auto ok = validate(mesh); !ok) return ok.error();
    constexpr auto kU32Max = std::numeric_limits<std::uint32_t>::max();
    if (mesh.nodes.size() > kU32Max || mesh.submeshes.size() > kU32Max || mesh.textures.size() > kU32Max)
        return fmt::make_error(fmt::ErrorCode::BadValue, 0, "too many records for 32-bit counts");

    // Each submesh's streams and indices as stored (plain or meshopt-coded), and their VENC
    // records, present when any submesh is not in the 1.0 layout. A submesh whose stored bytes and
    // record (but its position offset) equal an earlier one's uses that one's bytes (1.2).
    std::vector<StoredSubmesh> stored = store_submeshes(mesh.submeshes);
    std::vector<std::vector<std::uint8_t>> records;
    bool compact = false;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        fmt::ByteWriter record;
        write_geometry_record(record, mesh.submeshes[i], stored[i]);
        records.push_back(record.take());
        compact = compact || !mesh.submeshes[i].geometry.is_plain();
    }
    std::vector<SubmeshShape> shapes = shapes_of(stored);
    const std::vector<std::int32_t> sources = shared_geometry(mesh.submeshes, stored, records);
    for (std::size_t i = 0; i < shapes.size(); ++i) shapes[i].geometry_source = sources[i];

    // Textures with equal stored data store it once (1.2), and so does shared geometry; a file
    // with neither and without a coded morph atlas (1.2) stays 1.1.
    const std::vector<std::int32_t> shares = shared_texture_data(mesh);
    const auto is_shared = [](std::int32_t s) { return s >= 0; };
    const bool any_shared =
        std::any_of(shares.begin(), shares.end(), is_shared) || std::any_of(sources.begin(), sources.end(), is_shared);
    const bool coded_morph = !mesh.morph.targets.empty() && mesh.morph.encoding == MorphEncoding::Int16Meshopt;
    const std::uint16_t minor =
        std::max(any_shared ? kMinorShared : kMinorBase, coded_morph ? kMinorCodedMorph : kMinorBase);
    fmt::StringTableWriter strings;
    fmt::ContainerWriter file(kMagic, {kVersion.major, minor});

    fmt::ByteWriter prov;
    put_string(prov, strings, mesh.provenance.generator);
    put_string(prov, strings, mesh.provenance.generator_version);
    prov.u64(mesh.provenance.options_hash);
    prov.u64(0);

    fmt::ByteWriter nodes;
    for (const Node& n : mesh.nodes) {
        put_string(nodes, strings, n.name);
        nodes.f32s(n.aabb_min);
        nodes.f32s(n.aabb_max);
        nodes.u32(n.first_submesh);
        nodes.u32(n.submesh_count);
        nodes.u32(n.first_instance);
        nodes.u32(n.instance_count);
    }

    fmt::ByteWriter venc;
    for (const auto& record : records) venc.raw(record);
    const BlobLayout blobs = layout_blobs(shapes);
    if (blobs.vertex_bytes > kU32Max || blobs.index_bytes > kU32Max)
        return fmt::make_error(fmt::ErrorCode::BadValue, 0, "vertex or index data exceed 4 GiB");
    fmt::ByteWriter subm, vtxd, indx;
    for (std::size_t i = 0; i < mesh.submeshes.size(); ++i) {
        const Submesh& s = mesh.submeshes[i];
        subm.u32(s.node);
        subm.u32(s.material);
        subm.u32(s.variant_bits);
        subm.u32(s.vertex_count);
        subm.u32(static_cast<std::uint32_t>(s.index_type));
        subm.u32(static_cast<std::uint32_t>(s.indices.size()));
        subm.u32(blobs.index_offsets[i]);
        subm.u32(s.morph_first_target);
        subm.u32(s.morph_target_count);
        subm.u32(s.morph_base_texel);
        subm.u32(s.morph_texels_per_vertex);
        for (std::int32_t t : s.textures) subm.i32(t);
        for (std::uint32_t off : blobs.attribute_offsets[i]) subm.u32(off);
        subm.u32(static_cast<std::uint32_t>(sources[i] + 1));  // geometry_source (1.2)
        subm.zeros(kSubmeshRecordSize - (12 * 4 + kTextureSlotCount * 4 + kAttributeCount * 4));
        if (sources[i] >= 0) continue;  // stores nothing

        for (auto& stream : stored[i].streams) {
            if (stream.empty()) continue;
            vtxd.align(16);
            vtxd.raw(stream);
            std::vector<std::uint8_t>().swap(stream);  // peak memory: one copy of the blobs
        }
        indx.align(16);
        indx.raw(stored[i].indices);
        std::vector<std::uint8_t>().swap(stored[i].indices);
    }

    fmt::ByteWriter matl;
    for (const Material& m : mesh.materials) {
        matl.f32s(m.base_color_factor);
        matl.f32s(m.emissive_factor);
        matl.f32(m.emissive_strength);
        matl.f32(m.metallic_factor);
        matl.f32(m.roughness_factor);
        matl.f32(m.normal_scale);
        matl.f32(m.occlusion_strength);
        matl.f32(m.alpha_cutoff);
        matl.u32(static_cast<std::uint32_t>(m.alpha_mode));
        matl.u32(m.double_sided ? 1 : 0);
        matl.u32(0);
        for (const TextureTransform& slot : m.slots) {
            matl.u32(slot.texcoord);
            matl.f32s(slot.matrix);
            matl.u32(0);
        }
    }

    fmt::ByteWriter texr, texd;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges;  // each texture's (data_offset, data_size)
    for (std::size_t i = 0; i < mesh.textures.size(); ++i) {
        const Texture& t = mesh.textures[i];
        const bool encoded = t.encoding != TextureEncoding::Rgba8;
        if (shares[i] >= 0) {
            ranges.push_back(ranges[static_cast<std::size_t>(shares[i])]);
        } else {
            texd.align(16);
            const std::uint64_t start = texd.size();
            if (encoded) {  // the level directory: each stored file's size, then the files
                for (const auto& level : t.stored) texd.u32(static_cast<std::uint32_t>(level.size()));
            }
            for (const auto& level : encoded ? t.stored : t.mips) {
                texd.align(16);
                texd.raw(level);
            }
            if (texd.size() > kU32Max) return fmt::make_error(fmt::ErrorCode::BadValue, 0, "texture data exceed 4 GiB");
            ranges.emplace_back(static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(texd.size() - start));
        }
        texr.u32(t.width);
        texr.u32(t.height);
        texr.u32(t.mip_count());
        texr.u32(static_cast<std::uint32_t>(t.encoding));
        texr.u32(t.srgb ? 1 : t.unit_vectors ? 2 : 0);
        texr.u32(t.sampler.mag_filter);
        texr.u32(t.sampler.min_filter);
        texr.u32(t.sampler.wrap_s);
        texr.u32(t.sampler.wrap_t);
        texr.u32(ranges.back().first);
        texr.u32(ranges.back().second);
        texr.u32(encoded ? static_cast<std::uint32_t>(t.stored.size()) : 0);
    }

    file.add(kProv, prov.take());
    // Strings are complete once every record that names one is written.
    fmt::ByteWriter mrph;
    if (!mesh.morph.targets.empty()) {
        mrph.u32(mesh.morph.width);
        mrph.u32(mesh.morph.height);
        mrph.u32(static_cast<std::uint32_t>(mesh.morph.encoding));
        mrph.u32(static_cast<std::uint32_t>(mesh.morph.targets.size()));
        for (const MorphTarget& t : mesh.morph.targets) {
            put_string(mrph, strings, t.name);
            mrph.f32(t.default_weight);
            mrph.f32(t.max_error);
        }
    }
    file.add(kStrs, strings.take());
    file.add(kNode, nodes.take());
    file.add(kSubm, subm.take());
    if (compact) file.add(kVenc, venc.take());
    file.add(kMatl, matl.take());
    if (!mesh.textures.empty()) {
        file.add(kTexr, texr.take());
        file.add(kTexd, texd.take());
    }
    file.add(kVtxd, vtxd.take());
    file.add(kIndx, indx.take());
    if (!mesh.morph.targets.empty()) {
        file.add(kMrph, mrph.take());
        file.add(kMrpd, store_morph_data(mesh));
    }
    if (!mesh.instances.empty()) {
        fmt::ByteWriter inst;
        for (const Instance& k : mesh.instances) {
            inst.f32s(k.world);
            inst.u32(k.source_node);
            inst.u32(k.flags);
            inst.zeros(kInstanceStride - 16 * 4 - 8);
        }
        file.add(kInst, inst.take());
    }
    return file.finish();
}

}  // namespace verve::vmesh
