// The Draco decoder module (draco_module.h): the only code that links libdraco.
#include "draco_module.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include <draco/compression/decode.h>

namespace {

// glTF componentType values (tinygltf's TINYGLTF_COMPONENT_TYPE_*; the module does not include tinygltf).
constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;

void copy_message(const std::string& message, char* error, std::size_t error_size) {
    if (error_size == 0) return;
    const std::size_t n = std::min(message.size(), error_size - 1);
    std::memcpy(error, message.data(), n);
    error[n] = '\0';
}

const draco::Mesh& mesh_of(const VerveDracoMesh* m) {
    return *reinterpret_cast<const draco::Mesh*>(m);
}

VerveDracoMesh* decode(const unsigned char* data, std::size_t size, char* error, std::size_t error_size) {
    std::string why;
    try {
        draco::DecoderBuffer in;
        in.Init(reinterpret_cast<const char*>(data), size);
        auto type = draco::Decoder::GetEncodedGeometryType(&in);
        if (!type.ok()) {
            why = type.status().error_msg_string();
        } else if (type.value() != draco::TRIANGULAR_MESH) {
            why = "the stream is a point cloud, not a triangle mesh";
        } else {
            draco::Decoder decoder;
            auto result = decoder.DecodeMeshFromBuffer(&in);
            if (result.ok()) return reinterpret_cast<VerveDracoMesh*>(std::move(result).value().release());
            why = result.status().error_msg_string();
        }
    } catch (const std::bad_alloc&) {
        why = "out of memory";
    }
    copy_message(why, error, error_size);
    return nullptr;
}

void release(VerveDracoMesh* m) {
    delete reinterpret_cast<draco::Mesh*>(m);
}

std::uint32_t num_points(const VerveDracoMesh* m) {
    return mesh_of(m).num_points();
}

std::uint32_t num_faces(const VerveDracoMesh* m) {
    return mesh_of(m).num_faces();
}

int attribute_components(const VerveDracoMesh* m, std::uint32_t unique_id) {
    const draco::PointAttribute* att = mesh_of(m).GetAttributeByUniqueId(unique_id);
    return att == nullptr ? -1 : att->num_components();
}

template <class T>
int convert(const draco::PointAttribute& att, const draco::Mesh& mesh, std::uint32_t comps, unsigned char* out) {
    T value[16];
    for (std::uint32_t i = 0; i < mesh.num_points(); ++i) {
        const draco::AttributeValueIndex avi = att.mapped_index(draco::PointIndex(i));
        if (avi.value() >= att.size()) return 0;
        if (!att.ConvertValue<T>(avi, static_cast<std::int8_t>(comps), value)) return 0;
        std::memcpy(out + std::size_t{i} * comps * sizeof(T), value, comps * sizeof(T));
    }
    return 1;
}

int convert_attribute(const VerveDracoMesh* m, std::uint32_t unique_id, int type, std::uint32_t comps,
                      unsigned char* out) {
    const draco::Mesh& mesh = mesh_of(m);
    const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(unique_id);
    if (att == nullptr || comps == 0 || comps > 16) return 0;
    switch (type) {
        case kFloat: return convert<float>(*att, mesh, comps, out);
        case kByte: return convert<std::int8_t>(*att, mesh, comps, out);
        case kUnsignedByte: return convert<std::uint8_t>(*att, mesh, comps, out);
        case kShort: return convert<std::int16_t>(*att, mesh, comps, out);
        case kUnsignedShort: return convert<std::uint16_t>(*att, mesh, comps, out);
        case kUnsignedInt: return convert<std::uint32_t>(*att, mesh, comps, out);
        default: return 0;
    }
}

void faces(const VerveDracoMesh* m, std::uint32_t first, std::uint32_t count, std::uint32_t* out) {
    const draco::Mesh& mesh = mesh_of(m);
    std::size_t k = 0;
    for (draco::FaceIndex f(first); f < first + count; ++f) {
        for (int c = 0; c < 3; ++c) out[k++] = mesh.face(f)[c].value();
    }
}

constexpr VerveDracoApi kApi{decode, release, num_points, num_faces, attribute_components, convert_attribute, faces};

}  // namespace

extern "C" __attribute__((visibility("default"))) const VerveDracoApi* verve_gl_asset_gen_draco_api_v2() {
    return &kApi;
}
