// EXT_meshopt_compression / KHR_meshopt_compression: each compressed buffer view decoded with
// meshoptimizer into a new buffer, and the view pointed at it (see decompress.h).
//
// The rules checked before decoding are the extension's ("For the extension object to be
// valid, the following must hold"): the parent view's byteLength is byteStride * count;
// ATTRIBUTES strides are multiples of 4 in [4, 256]; TRIANGLES counts are multiples of 3;
// index strides are 2 or 4; filters only with ATTRIBUTES, OCTAHEDRAL with stride 4 or 8,
// QUATERNION with 8, EXPONENTIAL with a multiple of 4. meshoptimizer asserts several of them,
// so they are also what keeps hostile parameters away from its asserts.
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

#include "decompress_common.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/load/decompress.h"

namespace verve::gl_asset_gen {
namespace {

using namespace decompress_detail;

// Bytes a view may claim per compressed byte. The attribute codec stores at least 2 bits per
// 16 bytes (64:1), the index codecs at least a byte per triangle (12:1) or per index (4:1).
constexpr std::uint64_t kMaxExpansion = 256;

enum class Mode { Attributes, Triangles, Indices };
enum class Filter { None, Octahedral, Quaternion, Exponential, Color };

struct Params {
    std::uint64_t buffer = 0, offset = 0, length = 0, stride = 0, count = 0;
    Mode mode = Mode::Attributes;
    Filter filter = Filter::None;
};

struct ViewDecoder {
    Document& doc;
    const std::vector<bool>& placeholder;
    diag::Reporter& reporter;
    std::vector<unsigned char> decoded;  // the new buffer
    int decoded_buffer = -1;
    std::vector<int> filtered;  // views decoded through a filter

    bool fail(const char* code, const std::string& ptr, int view, const std::string& what) {
        reporter.error(
            code, doc.file, ptr,
            what + " (buffer view " + std::to_string(view) + ", read by " + readers_of_view(doc.model, view) + ")");
        return false;
    }

    bool parse(const tinygltf::Value& ext, const std::string& ptr, int view, bool khr, Params& p) {
        std::uint64_t offset = 0;
        if (!get_uint(ext, "buffer", p.buffer))
            return fail("MeshoptDecodeFailed", ptr + "/buffer", view, "is missing or not an index");
        if (ext.Has("byteOffset") && !get_uint(ext, "byteOffset", offset))
            return fail("MeshoptDecodeFailed", ptr + "/byteOffset", view, "is not a byte offset");
        p.offset = offset;
        if (!get_uint(ext, "byteLength", p.length))
            return fail("MeshoptDecodeFailed", ptr + "/byteLength", view, "is missing or not a length");
        if (!get_uint(ext, "byteStride", p.stride))
            return fail("MeshoptDecodeFailed", ptr + "/byteStride", view, "is missing or not a stride");
        if (!get_uint(ext, "count", p.count))
            return fail("MeshoptDecodeFailed", ptr + "/count", view, "is missing or not a count");
        std::string mode, filter = "NONE";
        if (!get_string(ext, "mode", mode))
            return fail("MeshoptDecodeFailed", ptr + "/mode", view, "is missing or not a string");
        if (ext.Has("filter") && !get_string(ext, "filter", filter))
            return fail("MeshoptDecodeFailed", ptr + "/filter", view, "is not a string");
        if (mode == "ATTRIBUTES") {
            p.mode = Mode::Attributes;
        } else if (mode == "TRIANGLES") {
            p.mode = Mode::Triangles;
        } else if (mode == "INDICES") {
            p.mode = Mode::Indices;
        } else {
            return fail("MeshoptDecodeFailed", ptr + "/mode", view,
                        "is \"" + mode + "\", not ATTRIBUTES, TRIANGLES or INDICES");
        }
        if (filter == "NONE") {
            p.filter = Filter::None;
        } else if (filter == "OCTAHEDRAL") {
            p.filter = Filter::Octahedral;
        } else if (filter == "QUATERNION") {
            p.filter = Filter::Quaternion;
        } else if (filter == "EXPONENTIAL") {
            p.filter = Filter::Exponential;
        } else if (filter == "COLOR" && khr) {
            return fail("MeshoptUnsupported", ptr + "/filter", view,
                        "COLOR needs meshoptimizer 0.23 or later; Debian 12's 0.18 has no decoder for it");
        } else {
            return fail("MeshoptDecodeFailed", ptr + "/filter", view, "is \"" + filter + "\", not a filter");
        }
        return true;
    }

    bool check(const Params& p, const tinygltf::BufferView& bv, const std::string& ptr, int view) {
        const auto& m = doc.model;
        if (p.buffer >= m.buffers.size())
            return fail("UNRESOLVED_REFERENCE", ptr + "/buffer", view,
                        "is " + std::to_string(p.buffer) + ", but the asset has " + std::to_string(m.buffers.size()) +
                            " buffers");
        if (p.buffer < placeholder.size() && placeholder[p.buffer])
            return fail("MeshoptDecodeFailed", ptr + "/buffer", view,
                        "names a fallback buffer, which holds no compressed data");
        const std::size_t size = m.buffers[p.buffer].data.size();
        if (p.offset > size || p.length > size - p.offset)
            return fail("BUFFER_VIEW_TOO_LONG", ptr, view,
                        "byteOffset " + std::to_string(p.offset) + " + byteLength " + std::to_string(p.length) +
                            " exceeds buffer " + std::to_string(p.buffer) + "'s " + std::to_string(size) +
                            " loaded bytes");
        if (p.stride == 0 || p.stride > 256 || p.count > kMaxDecodedBytes / p.stride)
            return fail("MeshoptDecodeFailed", ptr + "/byteStride", view,
                        "byteStride " + std::to_string(p.stride) + " with count " + std::to_string(p.count) +
                            " is out of range");
        const std::uint64_t bytes = p.stride * p.count;
        if (bytes != bv.byteLength)
            return fail("MeshoptDecodeFailed", ptr, view,
                        "byteStride " + std::to_string(p.stride) + " * count " + std::to_string(p.count) +
                            " is not the buffer view's byteLength " + std::to_string(bv.byteLength));
        if (bytes > kMaxExpansion * p.length + 1024)
            return fail(
                "MeshoptDecodeFailed", ptr, view,
                std::to_string(bytes) + " bytes cannot decode from " + std::to_string(p.length) + " compressed bytes");
        switch (p.mode) {
            case Mode::Attributes:
                if (p.stride % 4 != 0)
                    return fail("MeshoptDecodeFailed", ptr + "/byteStride", view,
                                "is " + std::to_string(p.stride) + ", but ATTRIBUTES needs a multiple of 4");
                break;
            case Mode::Triangles:
            case Mode::Indices:
                if (p.stride != 2 && p.stride != 4)
                    return fail("MeshoptDecodeFailed", ptr + "/byteStride", view,
                                "is " + std::to_string(p.stride) + ", but index data has a stride of 2 or 4");
                if (p.mode == Mode::Triangles && p.count % 3 != 0)
                    return fail("MeshoptDecodeFailed", ptr + "/count", view,
                                "is " + std::to_string(p.count) + ", not a multiple of 3 (TRIANGLES)");
                if (p.filter != Filter::None)
                    return fail("MeshoptDecodeFailed", ptr + "/filter", view, "is only allowed with ATTRIBUTES");
                break;
        }
        if ((p.filter == Filter::Octahedral && p.stride != 4 && p.stride != 8) ||
            (p.filter == Filter::Quaternion && p.stride != 8))
            return fail("MeshoptDecodeFailed", ptr + "/byteStride", view,
                        "is " + std::to_string(p.stride) + ", which the filter does not allow");
        return true;
    }

    bool decode_one(int view, const char* name, bool khr) {
        auto& bv = doc.model.bufferViews[static_cast<std::size_t>(view)];
        const std::string ptr = "/bufferViews/" + std::to_string(view) + "/extensions/" + name;
        Params p;
        if (!parse(bv.extensions.at(name), ptr, view, khr, p) || !check(p, bv, ptr, view)) return false;
        const unsigned char* src = doc.model.buffers[p.buffer].data.data() + p.offset;
        const auto src_size = static_cast<std::size_t>(p.length);
        const auto count = static_cast<std::size_t>(p.count);
        const auto stride = static_cast<std::size_t>(p.stride);
        if (p.mode == Mode::Attributes && src_size > 0 && src[0] == 0xa1)
            return fail("MeshoptUnsupported", ptr, view,
                        "attribute codec version 1 needs meshoptimizer 0.23 or later; Debian 12's 0.18 "
                        "decodes version 0 only");
        std::size_t at = 0;
        try {
            at = append_aligned(decoded, count * stride);
        } catch (const std::bad_alloc&) {
            return fail("MeshoptDecodeFailed", ptr, view, "out of memory for the decoded data");
        }
        unsigned char* dst = decoded.data() + at;
        int rc = 0;
        if (count > 0) {
            switch (p.mode) {
                case Mode::Attributes: rc = meshopt_decodeVertexBuffer(dst, count, stride, src, src_size); break;
                case Mode::Triangles: rc = meshopt_decodeIndexBuffer(dst, count, stride, src, src_size); break;
                case Mode::Indices: rc = meshopt_decodeIndexSequence(dst, count, stride, src, src_size); break;
            }
        }
        if (rc != 0) {
            decoded.resize(at);
            return fail(
                "MeshoptDecodeFailed", ptr, view,
                std::string(rc == -2 ? "the stream is truncated or has trailing bytes" : "the stream is malformed") +
                    " (meshoptimizer error " + std::to_string(rc) + ")");
        }
        if (count > 0) {
            switch (p.filter) {
                case Filter::Octahedral: meshopt_decodeFilterOct(dst, count, stride); break;
                case Filter::Quaternion: meshopt_decodeFilterQuat(dst, count, stride); break;
                case Filter::Exponential: meshopt_decodeFilterExp(dst, count, stride); break;
                case Filter::None:
                case Filter::Color: break;
            }
        }
        bv.buffer = decoded_buffer;
        bv.byteOffset = at;
        bv.extensions.erase(name);
        if (p.filter != Filter::None) filtered.push_back(view);
        return true;
    }

    // The extension allows a filtered view's accessor bounds to be exact for the fallback data
    // only: give such accessors the bounds of what was decoded (in the component domain, as glTF
    // declares them), so validate()'s ACCESSOR_MIN/MAX_MISMATCH checks the decoded data.
    void rebound_filtered() {
        auto& m = doc.model;
        for (auto& a : m.accessors) {
            if (a.bufferView < 0 || a.sparse.isSparse) continue;
            if (std::find(filtered.begin(), filtered.end(), a.bufferView) == filtered.end()) continue;
            const std::size_t comps = type_components(a.type), csize = component_size(a.componentType);
            if (comps == 0 || comps > 4 || csize == 0 || a.minValues.size() != comps || a.maxValues.size() != comps)
                continue;
            const auto& bv = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
            const std::size_t stride = bv.byteStride != 0 ? bv.byteStride : comps * csize;
            const std::size_t base = bv.byteOffset + a.byteOffset;
            if (a.count == 0 || base + (a.count - 1) * stride + comps * csize > decoded.size() ||
                a.byteOffset + (a.count - 1) * stride + comps * csize > bv.byteLength)
                continue;  // the accessor reader reports it
            for (std::size_t c = 0; c < comps; ++c) a.minValues[c] = INFINITY, a.maxValues[c] = -INFINITY;
            for (std::size_t i = 0; i < a.count; ++i) {
                for (std::size_t c = 0; c < comps; ++c) {
                    const unsigned char* e = decoded.data() + base + i * stride + c * csize;
                    double v = 0;
                    switch (a.componentType) {
                        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                            float f;
                            std::memcpy(&f, e, 4);
                            v = f;
                            break;
                        }
                        case TINYGLTF_COMPONENT_TYPE_BYTE: {
                            std::int8_t x;
                            std::memcpy(&x, e, 1);
                            v = x;
                            break;
                        }
                        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = *e; break;
                        case TINYGLTF_COMPONENT_TYPE_SHORT: {
                            std::int16_t x;
                            std::memcpy(&x, e, 2);
                            v = x;
                            break;
                        }
                        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                            std::uint16_t x;
                            std::memcpy(&x, e, 2);
                            v = x;
                            break;
                        }
                        default: {
                            std::uint32_t x;
                            std::memcpy(&x, e, 4);
                            v = x;
                            break;
                        }
                    }
                    a.minValues[c] = std::min(a.minValues[c], v);
                    a.maxValues[c] = std::max(a.maxValues[c], v);
                }
            }
        }
    }
};

}  // namespace

bool decode_meshopt(Document& doc, const std::vector<bool>& placeholder, diag::Reporter& reporter) {
    auto& m = doc.model;
    ViewDecoder d{doc, placeholder, reporter, {}, static_cast<int>(m.buffers.size()), {}};
    bool ok = true, any = false;
    for (std::size_t v = 0; v < m.bufferViews.size(); ++v) {
        for (const auto& [name, khr] :
             {std::pair{"EXT_meshopt_compression", false}, std::pair{"KHR_meshopt_compression", true}}) {
            if (m.bufferViews[v].extensions.count(name) == 0) continue;
            any = true;
            ok = d.decode_one(static_cast<int>(v), name, khr) && ok;
            break;  // the two extensions exclude each other on one view
        }
    }
    if (any) {
        d.rebound_filtered();
        append_decoded_buffer(m, "meshopt decoded", std::move(d.decoded));
    }
    return ok;
}

}  // namespace verve::gl_asset_gen
