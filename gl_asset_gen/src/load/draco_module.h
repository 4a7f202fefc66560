// The C interface of the Draco decoder module (draco_module.cpp), which decompress_draco.cpp
// loads with dlopen on the first KHR_draco_mesh_compression primitive. libdraco is the largest
// library gl_asset_gen links (2.8 MB, about 2,900 symbol relocations, half the dynamic loader's
// work at start-up, ~0.7 MB resident): an asset without Draco never pays for it.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" {

struct VerveDracoMesh;  // a decoded draco::Mesh, owned by the module

struct VerveDracoApi {
    // Decodes a Draco triangle-mesh stream; null with a NUL-terminated message of at most
    // `error_size` bytes in `error` when it does not decode (or is a point cloud).
    VerveDracoMesh* (*decode)(const unsigned char* data, std::size_t size, char* error, std::size_t error_size);
    void (*release)(VerveDracoMesh* mesh);
    std::uint32_t (*num_points)(const VerveDracoMesh* mesh);
    std::uint32_t (*num_faces)(const VerveDracoMesh* mesh);
    // The component count of the attribute with this unique id; -1 when the mesh has none.
    int (*attribute_components)(const VerveDracoMesh* mesh, std::uint32_t unique_id);
    // Every point's value of attribute `unique_id` as `components` values of glTF componentType
    // `gltf_component_type` (Draco's ConvertValue), packed at `out`. 0 when a value does not
    // convert (or the type is not one of the six integer and float glTF types).
    int (*convert_attribute)(const VerveDracoMesh* mesh, std::uint32_t unique_id, int gltf_component_type,
                             std::uint32_t components, unsigned char* out);
    // The point indices of faces [first, first + count), 3 a face, to `out` (count * 3 values);
    // a range, so the caller converts to the index accessor's type through a small buffer
    // instead of holding a second full-size copy of the faces.
    void (*faces)(const VerveDracoMesh* mesh, std::uint32_t first, std::uint32_t count, std::uint32_t* out);
};

using VerveDracoApiFn = const VerveDracoApi* (*)();

// Versioned with the struct above (v2: faces() takes a range), so a stale module fails to load
// with MissingModule instead of being called through the wrong signature.
inline constexpr const char* kVerveDracoApiSymbol = "verve_gl_asset_gen_draco_api_v2";
inline constexpr const char* kVerveDracoModuleName = "libverve_gl_asset_gen_draco.so";
}
