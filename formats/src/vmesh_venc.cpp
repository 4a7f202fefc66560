// The VENC record and the stored streams (vmesh_venc.h; docs/formats/vmesh.md, "Compact geometry").
#include "vmesh_venc.h"

#include <tbb/parallel_for.h>

#include <bit>
#include <cmath>
#include <string>

#include "verve/formats/vmesh_geometry.h"
#include "vmesh_coding.h"

namespace verve::vmesh {

namespace {

using fmt::ErrorCode;
using fmt::make_error;

constexpr std::uint32_t kFlagMeshopt = 1u << 0;
constexpr std::array<float, 4> kIdentityUv{0, 0, 1, 1};

// The significant bits a format may declare: Float32 32, octahedral 8 / 16, unorm colour 8 / 16,
// unorm16 positions and uvs 1..16.
bool bits_allowed(Attribute a, StreamFormat f, std::uint32_t bits) {
    switch (f) {
        case StreamFormat::Float32: return bits == 32;
        case StreamFormat::Oct8:
        case StreamFormat::Unorm8: return bits == 8;
        case StreamFormat::Oct16: return bits == 16;
        case StreamFormat::Unorm16: return a == Attribute::Color ? bits == 16 : bits >= 1 && bits <= 16;
    }
    return false;
}

std::string stream_name(std::size_t index, Attribute a) {
    return "submesh " + std::to_string(index) + " " + std::string(attribute_name(a)) + " stream";
}

std::vector<std::uint8_t> plain_bytes(const Submesh& s, std::size_t a) {
    const GeometryEncoding& g = s.geometry;
    if (g.formats[a] != StreamFormat::Float32) return g.packed[a];
    fmt::ByteWriter w;
    w.f32_array(s.attributes[a]);
    return w.take();
}

// The integer streams have fields whose value the format fixes (padding, the tangent sign's
// magnitude); any other value is a corrupt or non-canonical file.
std::string packed_problem(Attribute a, StreamFormat f, std::span<const std::uint8_t> p, std::uint32_t count) {
    const std::uint32_t stride = stream_stride(a, f);
    for (std::uint32_t v = 0; v < count; ++v) {
        const std::uint8_t* x = p.data() + std::size_t{v} * stride;
        auto bad = [&](const char* what) { return "vertex " + std::to_string(v) + ": " + what; };
        if (a == Attribute::Position && (x[6] | x[7]) != 0) return bad("position padding is not zero");
        if (a == Attribute::Normal && f == StreamFormat::Oct8 && (x[2] | x[3]) != 0)
            return bad("normal padding is not zero");
        if (a == Attribute::Tangent) {
            if (f == StreamFormat::Oct8) {
                if ((x[2] != 127 && x[2] != 129) || x[3] != 0) return bad("tangent sign is not +-127 followed by 0");
            } else {
                const unsigned sign = x[4] | (x[5] << 8);
                if ((sign != 32767 && sign != 32769) || (x[6] | x[7]) != 0)
                    return bad("tangent sign is not +-32767 followed by 0");
            }
        }
    }
    return {};
}

std::string transform_problem(const GeometryEncoding& g) {
    const bool unorm_position = g.formats[0] == StreamFormat::Unorm16;
    const bool finite = std::isfinite(g.position_offset[0]) && std::isfinite(g.position_offset[1]) &&
                        std::isfinite(g.position_offset[2]) && std::isfinite(g.position_scale);
    if (unorm_position ? !(finite && g.position_scale >= 0)
                       : (g.position_offset != std::array<float, 3>{0, 0, 0} || g.position_scale != 1.0f))
        return "position transform must be finite with scale >= 0 (unorm16) or the identity (float32)";
    for (std::size_t set = 0; set < 2; ++set) {
        const auto& t = g.uv_transform[set];
        bool ok = true;
        for (float v : t) ok = ok && std::isfinite(v);
        if (g.formats[static_cast<std::size_t>(Attribute::Uv0) + set] == StreamFormat::Unorm16
                ? !(ok && t[2] >= 0 && t[3] >= 0)
                : t != kIdentityUv)
            return "uv" + std::to_string(set) + " transform must be finite with scales >= 0 (unorm16) or {0, 0, 1, 1}";
    }
    return {};
}

}  // namespace

static void store_stream(const Submesh& s, std::size_t a, StoredSubmesh& out) {
    const GeometryEncoding& g = s.geometry;
    if (s.attributes[a].empty() && g.packed[a].empty()) return;
    std::vector<std::uint8_t> plain = plain_bytes(s, a);
    if (g.meshopt) {
        out.streams[a] = encode_vertices(plain, s.vertex_count, stream_stride(static_cast<Attribute>(a), g.formats[a]));
    } else {
        out.streams[a] = std::move(plain);
    }
}

static void store_indices(const Submesh& s, StoredSubmesh& out) {
    if (s.geometry.meshopt) {
        out.indices = encode_indices(s.indices, s.vertex_count);
        return;
    }
    fmt::ByteWriter w;
    if (s.index_type == IndexType::U32) {
        w.u32_array(s.indices);
    } else {
        w.u16_array(s.indices);
    }
    out.indices = w.take();
}

std::vector<StoredSubmesh> store_submeshes(const std::vector<Submesh>& submeshes) {
    // One task per stream and per index buffer: meshopt's encoders are serial, and a scene is often
    // one large submesh whose position, normal, uv and index codings then run side by side. Each
    // task writes only its own slot, so the bytes do not depend on the schedule.
    constexpr std::size_t kTasks = kAttributeCount + 1;
    std::vector<StoredSubmesh> out(submeshes.size());
    tbb::parallel_for(std::size_t{0}, submeshes.size() * kTasks, [&](std::size_t k) {
        const std::size_t i = k / kTasks, a = k % kTasks;
        if (a == kAttributeCount) {
            store_indices(submeshes[i], out[i]);
        } else {
            store_stream(submeshes[i], a, out[i]);
        }
    });
    return out;
}

void write_geometry_record(fmt::ByteWriter& w, const Submesh& s, const StoredSubmesh& stored) {
    const GeometryEncoding& g = s.geometry;
    for (StreamFormat f : g.formats) w.u32(static_cast<std::uint32_t>(f));
    for (std::size_t a = 0; a < kAttributeCount; ++a)
        w.u32(g.meshopt ? static_cast<std::uint32_t>(stored.streams[a].size()) : 0);
    w.u32(g.meshopt ? static_cast<std::uint32_t>(stored.indices.size()) : 0);
    w.u32(g.meshopt ? kFlagMeshopt : 0);
    w.f32s(g.position_offset);
    w.f32(g.position_scale);
    w.f32s(g.uv_transform[0]);
    w.f32s(g.uv_transform[1]);
    for (std::size_t a = 0; a < kAttributeCount; ++a) {
        const bool present = !stored.streams[a].empty();
        std::uint32_t bits = 0;
        if (present) bits = g.formats[a] == StreamFormat::Float32 ? 32 : g.bits[a];
        w.u8(static_cast<std::uint8_t>(bits));
    }
    w.zeros(kGeometryRecordSize - 110);
}

fmt::Result<GeometryRecord> read_geometry_record(fmt::ByteReader& r, std::uint64_t at, std::size_t index,
                                                 const std::array<bool, kAttributeCount>& present) {
    GeometryRecord out;
    GeometryEncoding& g = out.encoding;
    const std::string who = "submesh " + std::to_string(index) + " (VENC)";
    std::array<std::uint32_t, kAttributeCount> formats{};
    for (auto& f : formats) f = r.u32();
    for (auto& c : out.coded_sizes) c = r.u32();
    out.index_coded_size = r.u32();
    const std::uint32_t flags = r.u32();
    g.position_offset = r.f32s<3>();
    g.position_scale = r.f32();
    g.uv_transform[0] = r.f32s<4>();
    g.uv_transform[1] = r.f32s<4>();
    std::array<std::uint32_t, kAttributeCount> bits{};
    for (auto& b : bits) b = r.u8();
    for (std::size_t k = 110; k < kGeometryRecordSize; ++k)
        if (r.u8() != 0) return make_error(ErrorCode::BadValue, at + k, who + ": reserved byte is not zero");
    if ((flags & ~kFlagMeshopt) != 0) return make_error(ErrorCode::BadValue, at + 52, who + ": unknown flags set");
    g.meshopt = (flags & kFlagMeshopt) != 0;
    for (std::size_t a = 0; a < kAttributeCount; ++a) {
        const auto attribute = static_cast<Attribute>(a);
        const std::string name = who + " " + std::string(attribute_name(attribute));
        if (!present[a]) {
            if (formats[a] != 0 || out.coded_sizes[a] != 0 || bits[a] != 0)
                return make_error(ErrorCode::BadValue, at + 4 * a,
                                  name + ": an absent stream has format, size and bits 0");
            continue;
        }
        if (formats[a] > static_cast<std::uint32_t>(StreamFormat::Oct16) ||
            stream_stride(attribute, static_cast<StreamFormat>(formats[a])) == 0)
            return make_error(ErrorCode::BadValue, at + 4 * a,
                              name + ": format " + std::to_string(formats[a]) + " is not one this attribute takes");
        g.formats[a] = static_cast<StreamFormat>(formats[a]);
        if (!bits_allowed(attribute, g.formats[a], bits[a]))
            return make_error(ErrorCode::BadValue, at + 104 + a,
                              name + ": " + std::to_string(bits[a]) + " bits do not fit format " +
                                  std::string(stream_format_name(g.formats[a])));
        g.bits[a] = static_cast<std::uint8_t>(bits[a] == 32 ? 0 : bits[a]);
        if (g.meshopt != (out.coded_sizes[a] != 0))
            return make_error(ErrorCode::BadValue, at + 24 + 4 * a,
                              name + ": a coded size is given exactly when the submesh is meshopt-coded");
    }
    if (g.meshopt != (out.index_coded_size != 0))
        return make_error(ErrorCode::BadValue, at + 48, who + ": index coded size is given exactly when meshopt-coded");
    if (const std::string why = transform_problem(g); !why.empty())
        return make_error(ErrorCode::BadValue, at + 56, who + ": " + why);
    return out;
}

std::uint64_t stored_stream_bytes(const GeometryRecord& g, Attribute a, std::uint32_t vertex_count) {
    const auto ai = static_cast<std::size_t>(a);
    if (g.encoding.meshopt) return g.coded_sizes[ai];
    return std::uint64_t{vertex_count} * stream_stride(a, g.encoding.formats[ai]);
}

std::uint64_t stored_index_bytes(const GeometryRecord& g, std::uint32_t index_count, std::uint32_t index_size) {
    if (g.encoding.meshopt) return g.index_coded_size;
    return std::uint64_t{index_count} * index_size;
}

fmt::Result<void> load_stream(Submesh& s, std::size_t index, Attribute a, const GeometryRecord& g,
                              std::span<const std::uint8_t> stored, std::uint64_t at) {
    const auto ai = static_cast<std::size_t>(a);
    const StreamFormat f = g.encoding.formats[ai];
    const std::uint32_t stride = stream_stride(a, f);
    std::vector<std::uint8_t> plain;
    if (g.encoding.meshopt) {
        // meshopt's vertex codec spends at least 4 bytes per 256 vertex bytes (2 header bits per
        // byte of 16 vertices): a longer claim is corrupt, and is refused before allocating it.
        if (std::uint64_t{s.vertex_count} * stride > 64 * std::uint64_t{stored.size()} + 64 * 256)
            return make_error(ErrorCode::BadValue, at,
                              "VTXD offset " + std::to_string(at) + ": " + stream_name(index, a) + ": " +
                                  std::to_string(stored.size()) + " coded bytes cannot hold " +
                                  std::to_string(s.vertex_count) + " vertices");
        std::string why;
        if (!decode_vertices(stored, s.vertex_count, stride, plain, why))
            return make_error(ErrorCode::BadValue, at,
                              "VTXD offset " + std::to_string(at) + ": " + stream_name(index, a) + " (meshopt, " +
                                  std::to_string(stored.size()) + " bytes): " + why);
    } else {
        plain.assign(stored.begin(), stored.end());
    }
    if (f == StreamFormat::Float32) {
        std::vector<float>& out = s.attributes[ai].edit();
        out.resize(std::size_t{s.vertex_count} * kAttributeComponents[ai]);
        fmt::ByteReader r(plain);
        r.f32_array(out);
        return {};
    }
    if (const std::string why = packed_problem(a, f, plain, s.vertex_count); !why.empty())
        return make_error(ErrorCode::BadValue, at,
                          "VTXD offset " + std::to_string(at) + ": " + stream_name(index, a) + ": " + why);
    s.geometry.packed[ai] = std::move(plain);
    return {};
}

fmt::Result<void> load_indices(Submesh& s, std::size_t index, const GeometryRecord& g, std::uint32_t index_count,
                               std::span<const std::uint8_t> stored, std::uint64_t at) {
    const std::string who = "INDX offset " + std::to_string(at) + ": submesh " + std::to_string(index) + " indices";
    if (!g.encoding.meshopt) {
        fmt::ByteReader r(stored);
        std::vector<std::uint32_t>& out = s.indices.edit();
        out.resize(index_count);
        for (auto& ix : out) ix = s.index_type == IndexType::U16 ? r.u16() : r.u32();
        return {};
    }
    // The index codec writes one code byte per triangle, and takes whole triangles only.
    if (index_count % 3 != 0 || index_count / 3 > stored.size())
        return make_error(ErrorCode::BadValue, at,
                          who + ": " + std::to_string(stored.size()) + " coded bytes cannot hold " +
                              std::to_string(index_count) + " triangle-list indices");
    std::string why;
    if (!decode_indices(stored, index_count, s.indices.edit(), why))
        return make_error(ErrorCode::BadValue, at,
                          who + " (meshopt, " + std::to_string(stored.size()) + " bytes): " + why);
    return {};
}

}  // namespace verve::vmesh

namespace verve::vmesh {

std::string geometry_problem(const Submesh& s, const Submesh* source) {
    const GeometryEncoding& g = s.geometry;
    for (std::size_t a = 0; a < kAttributeCount; ++a) {
        const auto attribute = static_cast<Attribute>(a);
        const std::string name(attribute_name(attribute));
        const StreamFormat f = g.formats[a];
        if (s.attributes[a].empty()) {
            if (f != StreamFormat::Float32 || !g.packed[a].empty()) return "absent " + name + " stream has an encoding";
            continue;
        }
        const std::uint32_t stride = stream_stride(attribute, f);
        if (stride == 0) return name + " stream cannot take format " + std::string(stream_format_name(f));
        if (f == StreamFormat::Float32) {
            if (!g.packed[a].empty()) return "float32 " + name + " stream has packed bytes";
            continue;
        }
        if (!bits_allowed(attribute, f, g.bits[a]))
            return name + " stream declares " + std::to_string(g.bits[a]) + " bits for " +
                   std::string(stream_format_name(f));
        if (g.packed[a].size() != std::uint64_t{s.vertex_count} * stride)
            return name + " stream has " + std::to_string(g.packed[a].size()) + " packed bytes, expected " +
                   std::to_string(s.vertex_count) + " x " + std::to_string(stride);
        if (source && g.packed[a].shares_buffer_with(source->geometry.packed[a])) continue;  // checked with it
        if (const std::string why = packed_problem(attribute, f, g.packed[a], s.vertex_count); !why.empty())
            return name + " stream: " + why;
    }
    return transform_problem(g);
}

}  // namespace verve::vmesh
