// KHR_draco_mesh_compression: each compressed primitive decoded with the Draco library into new
// tightly packed buffer views (see decompress.h).
//
// The extension's mapping: extension.attributes maps a glTF attribute name to the unique id of
// a Draco attribute; the glTF accessor that the primitive names for that attribute keeps its
// type, componentType and normalized flag, and takes the decoded values (Draco dequantises
// positions, normals and texture coordinates itself). The indices accessor takes the decoded
// faces, in order. A Draco point is a glTF vertex, so every decoded accessor has num_points
// elements and the indices accessor num_faces * 3. libdraco itself lives in a module loaded on
// the first compressed primitive (draco_module.h says why).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "decompress_common.h"
#include "draco_module.h"
#include "module_loader.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/load/decompress.h"

namespace verve::gl_asset_gen {
namespace {

using namespace decompress_detail;

struct DracoModule {
    const VerveDracoApi* api = nullptr;
    std::string error;
};

// The Draco module, loaded once (thread-safe static initialisation); see module_loader.h for
// where it is searched.
const DracoModule& draco_module() {
    static const DracoModule module = [] {
        DracoModule m;
        const LoadedModule loaded = load_module("VERVE_GL_ASSET_GEN_DRACO_MODULE", kVerveDracoModuleName,
                                                kDracoModuleBuildPath, {kVerveDracoApiSymbol}, "Draco decoder module");
        m.error = loaded.error;
        if (!loaded.symbols.empty()) m.api = reinterpret_cast<VerveDracoApiFn>(loaded.symbols[0])();
        if (m.api == nullptr && m.error.empty()) m.error = "the Draco decoder module returned no interface";
        return m;
    }();
    return module;
}

// A decoded mesh, released by the module that made it.
struct DracoMesh {
    const VerveDracoApi* api;
    VerveDracoMesh* mesh;
    DracoMesh(const VerveDracoApi* a, VerveDracoMesh* m) : api(a), mesh(m) {}
    ~DracoMesh() {
        if (mesh != nullptr) api->release(mesh);
    }
    DracoMesh(const DracoMesh&) = delete;
    DracoMesh& operator=(const DracoMesh&) = delete;
};

struct PrimitiveDecoder {
    Document& doc;
    diag::Reporter& reporter;
    std::vector<unsigned char> decoded;  // the new buffer
    int decoded_buffer = -1;

    // Accessors the primitive's Draco data feeds, for messages.
    static std::string fed(const tinygltf::Primitive& prim, const tinygltf::Value& attributes) {
        std::string out;
        if (prim.indices >= 0) out = "/accessors/" + std::to_string(prim.indices) + " (indices)";
        for (const auto& key : attributes.Keys()) {
            const auto it = prim.attributes.find(key);
            if (it == prim.attributes.end()) continue;
            out += (out.empty() ? "/accessors/" : ", /accessors/") + std::to_string(it->second) + " (" + key + ")";
        }
        return out.empty() ? std::string("no accessor") : out;
    }

    // A new view of `bytes` bytes in the decoded buffer for accessor `a`; returns its data.
    unsigned char* new_view(tinygltf::Accessor& a, std::size_t bytes) {
        const std::size_t at = append_aligned(decoded, bytes);
        tinygltf::BufferView bv;
        bv.buffer = decoded_buffer;
        bv.byteOffset = at;
        bv.byteLength = bytes;
        doc.model.bufferViews.push_back(bv);
        a.bufferView = static_cast<int>(doc.model.bufferViews.size() - 1);
        a.byteOffset = 0;
        return decoded.data() + at;
    }

    bool attribute(const DracoMesh& mesh, std::uint32_t id, std::uint32_t att_components, int index,
                   const std::string& name) {
        const std::uint32_t points = mesh.api->num_points(mesh.mesh);
        auto& a = doc.model.accessors[static_cast<std::size_t>(index)];
        const std::string ptr = "/accessors/" + std::to_string(index);
        const std::uint32_t comps = type_components(a.type);
        const std::uint32_t csize = component_size(a.componentType);
        if (comps == 0 || comps > 4 || csize == 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
            return fail("DracoCountMismatch", ptr, name + " is not a SCALAR or VECn accessor of a glTF type");
        if (att_components != comps)
            return fail("DracoCountMismatch", ptr,
                        name + " has " + std::to_string(comps) + " components, but Draco attribute " +
                            std::to_string(id) + " has " + std::to_string(att_components));
        if (a.count != points)
            return fail("DracoCountMismatch", ptr + "/count",
                        "is " + std::to_string(a.count) + ", but the Draco stream decodes " + std::to_string(points) +
                            " points for " + name);
        unsigned char* out = new_view(a, std::size_t{points} * comps * csize);
        const bool ok = mesh.api->convert_attribute(mesh.mesh, id, a.componentType, comps, out) != 0;
        a.sparse.isSparse = false;
        if (ok && a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT && a.minValues.size() == comps &&
            a.maxValues.size() == comps) {
            // The declared bounds are the original data's; the decoded data is quantised, so
            // validate() (ACCESSOR_MIN/MAX_MISMATCH) gets the bounds of what was decoded.
            const auto* f = reinterpret_cast<const float*>(out);
            for (std::uint32_t c = 0; c < comps; ++c) a.minValues[c] = INFINITY, a.maxValues[c] = -INFINITY;
            for (std::size_t i = 0; i < std::size_t{points} * comps; ++i) {
                a.minValues[i % comps] = std::min<double>(a.minValues[i % comps], f[i]);
                a.maxValues[i % comps] = std::max<double>(a.maxValues[i % comps], f[i]);
            }
        }
        if (!ok)
            return fail("DracoDecodeFailed", ptr,
                        "Draco attribute " + std::to_string(id) + " (" + name +
                            ") cannot be converted to the accessor's componentType");
        return true;
    }

    bool indices(const DracoMesh& mesh, tinygltf::Primitive& prim) {
        const std::uint32_t faces = mesh.api->num_faces(mesh.mesh);
        const std::uint64_t n = std::uint64_t{faces} * 3;
        if (prim.indices < 0 || static_cast<std::size_t>(prim.indices) >= doc.model.accessors.size()) {
            // Not indexed in the glTF: the faces become a new u32 index accessor.
            tinygltf::Accessor a;
            a.type = TINYGLTF_TYPE_SCALAR;
            a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
            a.count = static_cast<std::size_t>(n);
            doc.model.accessors.push_back(a);
            prim.indices = static_cast<int>(doc.model.accessors.size() - 1);
        }
        auto& a = doc.model.accessors[static_cast<std::size_t>(prim.indices)];
        const std::string ptr = "/accessors/" + std::to_string(prim.indices);
        std::uint64_t max = 0;
        switch (a.componentType) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: max = 0xff; break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: max = 0xffff; break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: max = 0xffffffffu; break;
            default:
                return fail("INVALID_INDEX_ACCESSOR", ptr + "/componentType",
                            "is " + std::to_string(a.componentType) + ", but indices are unsigned byte, short or int");
        }
        if (a.count != n)
            return fail("DracoCountMismatch", ptr + "/count",
                        "is " + std::to_string(a.count) + ", but the Draco stream decodes " + std::to_string(faces) +
                            " triangles (" + std::to_string(n) + " indices)");
        const std::uint32_t csize = component_size(a.componentType);
        unsigned char* out = new_view(a, static_cast<std::size_t>(n) * csize);
        a.sparse.isSparse = false;
        // Through a chunk of faces, not a second full-size copy (up to kMaxDecodedBytes).
        constexpr std::uint32_t kChunkFaces = 16384;
        std::vector<std::uint32_t> chunk(std::size_t{kChunkFaces} * 3);
        for (std::uint32_t first = 0; first < faces; first += kChunkFaces) {
            const std::uint32_t count = std::min(kChunkFaces, faces - first);
            mesh.api->faces(mesh.mesh, first, count, chunk.data());
            for (std::size_t i = 0; i < std::size_t{count} * 3; ++i) {
                const std::size_t k = std::size_t{first} * 3 + i;
                const std::uint32_t v = chunk[i];
                if (v > max)
                    return fail("DracoCountMismatch", ptr,
                                "decoded index " + std::to_string(k) + " is " + std::to_string(v) +
                                    ", more than the componentType holds");
                if (csize == 1) {
                    out[k] = static_cast<unsigned char>(v);
                } else if (csize == 2) {
                    const auto s = static_cast<std::uint16_t>(v);
                    std::memcpy(out + k * 2, &s, 2);
                } else {
                    std::memcpy(out + k * 4, &v, 4);
                }
            }
        }
        return true;
    }

    bool fail(const char* code, const std::string& ptr, const std::string& message) {
        reporter.error(code, doc.file, ptr, message);
        return false;
    }

    bool decode_one(std::size_t mi, std::size_t pi) {
        auto& m = doc.model;
        auto& prim = m.meshes[mi].primitives[pi];
        const std::string ptr =
            "/meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(pi) + "/extensions/" + kDraco;
        const tinygltf::Value& ext = prim.extensions.at(kDraco);
        std::uint64_t view = 0;
        if (!get_uint(ext, "bufferView", view))
            return fail("DracoDecodeFailed", ptr + "/bufferView", "is missing or not an index");
        if (!ext.Has("attributes") || !ext.Get("attributes").IsObject())
            return fail("DracoDecodeFailed", ptr + "/attributes", "is missing or not an object");
        const tinygltf::Value attributes = ext.Get("attributes");
        if (view >= m.bufferViews.size())
            return fail("UNRESOLVED_REFERENCE", ptr + "/bufferView",
                        "is " + std::to_string(view) + ", but the asset has " + std::to_string(m.bufferViews.size()) +
                            " buffer views");
        const auto& bv = m.bufferViews[view];
        if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m.buffers.size())
            return fail("UNRESOLVED_REFERENCE", "/bufferViews/" + std::to_string(view) + "/buffer",
                        "is " + std::to_string(bv.buffer) + ", but the asset has " + std::to_string(m.buffers.size()) +
                            " buffers");
        const auto& data = m.buffers[static_cast<std::size_t>(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            return fail("BUFFER_VIEW_TOO_LONG", "/bufferViews/" + std::to_string(view),
                        "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                            std::to_string(bv.byteLength) + " exceeds the buffer's " + std::to_string(data.size()) +
                            " loaded bytes");
        const std::string readers = fed(prim, attributes);

        const DracoModule& module = draco_module();
        if (module.api == nullptr) return fail("DracoDecodeFailed", ptr, module.error);
        char why[512] = {0};
        const DracoMesh mesh{module.api,
                             module.api->decode(data.data() + bv.byteOffset, bv.byteLength, why, sizeof why)};
        if (mesh.mesh == nullptr)
            return fail("DracoDecodeFailed", ptr,
                        "does not decode (" + std::string(why) + "), so " + readers + " have no data");
        // Every decoded accessor below is at most this large; checked before any allocation.
        if (std::uint64_t{module.api->num_points(mesh.mesh)} * 64 > kMaxDecodedBytes ||
            std::uint64_t{module.api->num_faces(mesh.mesh)} * 12 > kMaxDecodedBytes)
            return fail("DracoDecodeFailed", ptr, "decodes more points or faces than gl_asset_gen accepts");

        bool ok = true;
        for (const auto& key : attributes.Keys()) {
            const tinygltf::Value& id = attributes.Get(key);
            const auto it = prim.attributes.find(key);
            if (it == prim.attributes.end()) {
                ok = fail("DracoAttributeMissing", ptr + "/attributes/" + diag::pointer_token(key),
                          "names " + key + ", which the primitive's attributes lack") &&
                     ok;
                continue;
            }
            if (!id.IsInt() || id.Get<int>() < 0) {
                ok = fail("DracoAttributeMissing", ptr + "/attributes/" + diag::pointer_token(key),
                          "is not a Draco attribute id") &&
                     ok;
                continue;
            }
            const auto unique_id = static_cast<std::uint32_t>(id.Get<int>());
            const int att_components = module.api->attribute_components(mesh.mesh, unique_id);
            if (att_components < 0) {
                ok = fail("DracoAttributeMissing", ptr + "/attributes/" + diag::pointer_token(key),
                          "is " + std::to_string(id.Get<int>()) +
                              ", but the Draco stream has no attribute with that id") &&
                     ok;
                continue;
            }
            if (it->second < 0 || static_cast<std::size_t>(it->second) >= m.accessors.size())
                continue;  // the reader reports it
            ok = attribute(mesh, unique_id, static_cast<std::uint32_t>(att_components), it->second, key) && ok;
        }
        ok = ok && indices(mesh, prim);
        if (ok) prim.extensions.erase(kDraco);
        return ok;
    }
};

}  // namespace

bool decode_draco(Document& doc, diag::Reporter& reporter) {
    auto& m = doc.model;
    PrimitiveDecoder d{doc, reporter, {}, static_cast<int>(m.buffers.size())};
    bool ok = true, any = false;
    for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
        for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
            if (m.meshes[mi].primitives[pi].extensions.count(kDraco) == 0) continue;
            any = true;
            ok = d.decode_one(mi, pi) && ok;
        }
    }
    if (any) append_decoded_buffer(m, "draco decoded", std::move(d.decoded));
    return ok;
}

}  // namespace verve::gl_asset_gen
