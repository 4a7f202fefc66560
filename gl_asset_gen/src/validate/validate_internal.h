// Internals of the validator (validate.h is the public side): the issue collector, the catalogue
// of codes and severities, the context every check reads, and the entry points of the focused
// files (validate_glb.cpp, validate_schema.cpp, validate_references.cpp, validate_extensions.cpp,
// validate_uris.cpp, validate_accessors.cpp, validate_accessor_data.cpp, validate_skins.cpp,
// validate_animations.cpp, validate_unused.cpp, validate_skin_data.cpp, validate_images.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "verve/diag/diagnostics.h"

namespace tinygltf {
class Model;
}

namespace verve::gl_asset_gen::validation {

using json = nlohmann::json;

// glTF-Validator's severity of `code` (every code we emit is in the catalogue; an unknown code is
// an Error, so a typo cannot hide a problem).
diag::Severity severity_of(std::string_view code);

// Collects issues with the catalogue's severity. Every check appends here; aggregation and
// --ignore happen when the report is built.
class Issues {
  public:
    explicit Issues(std::string file) : file_(std::move(file)) {}
    void add(std::string_view code, std::string pointer, std::string message);
    void at_offset(std::string_view code, std::uint64_t offset, std::string message);
    bool has_errors() const;
    std::vector<diag::Diagnostic>& list() { return list_; }
    const std::vector<diag::Diagnostic>& list() const { return list_; }
    const std::string& file() const { return file_; }

  private:
    std::string file_;
    std::vector<diag::Diagnostic> list_;
};

// The parts of a .glb (validate_glb.cpp). `json` is empty when no JSON chunk was found.
struct GlbParts {
    std::string_view json;
    // The BIN chunk, when there is one: a view into the file's bytes (a copy was 13.7k page faults
    // and a serial 56 MB memcpy on a 56 MB .glb, for a compile that reads it nowhere).
    std::optional<std::span<const std::uint8_t>> bin;
    bool fatal = false;  // the container is too broken to read on
};
GlbParts check_glb(const std::vector<std::uint8_t>& bytes, Issues& issues);

// "/a/b" + token (escaped per RFC 6901).
std::string child(const std::string& pointer, std::string_view token);
std::string child(const std::string& pointer, std::size_t index);
// The JSON value as the validator prints it in messages: 'text', 42, [], {}, null.
std::string show(const json& v);

// An index-valued property: a non-negative integer (1.0 counts: JSON has one number type).
std::optional<std::size_t> as_index(const json& v);
// o[key] when it has the type of `fallback`, `fallback` otherwise (nlohmann's value() throws on
// a type mismatch, which hostile input must never reach).
template <class T>
T get_or(const json& o, std::string_view key, T fallback) {
    if (!o.is_object()) return fallback;
    const auto it = o.find(key);
    if (it == o.end()) return fallback;
    if constexpr (std::is_same_v<T, bool>) {
        return it->is_boolean() ? it->get<bool>() : fallback;
    } else if constexpr (std::is_integral_v<T>) {
        if (it->is_number_integer()) {
            const auto v = it->get<std::int64_t>();
            return v >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
                           (v < 0 ||
                            static_cast<std::uint64_t>(v) <= static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
                       ? static_cast<T>(v)
                       : fallback;
        }
        if (it->is_number_float()) {
            const double d = it->get<double>();
            return d >= -9e15 && d <= 9e15 && std::floor(d) == d &&
                           d >= static_cast<double>(std::numeric_limits<T>::min()) &&
                           d <= static_cast<double>(std::numeric_limits<T>::max())
                       ? static_cast<T>(d)
                       : fallback;
        }
        return fallback;
    } else if constexpr (std::is_same_v<T, std::string>) {
        return it->is_string() ? it->get<std::string>() : fallback;
    } else {
        return *it;
    }
}

// Number of elements of root[collection], 0 when absent or not an array.
std::size_t collection_size(const json& root, std::string_view collection);
// root[collection][index] when it is an object, nullptr otherwise.
const json* element(const json& root, std::string_view collection, std::size_t index);

// f(object, "/collection/i", i) for every element of root[collection] that is an object: the walk
// every per-object check starts with.
template <class F>
void for_each_object(const json& root, std::string_view collection, F&& f) {
    const auto it = root.find(collection);
    if (it == root.end() || !it->is_array()) return;
    const std::string prefix = "/" + std::string(collection) + "/";
    for (std::size_t i = 0; i < it->size(); ++i) {
        if ((*it)[i].is_object()) f((*it)[i], prefix + std::to_string(i), i);
    }
}
// o[key] when it is an array / an object, nullptr otherwise.
const json* array_at(const json& o, std::string_view key);
const json* object_at(const json& o, std::string_view key);
// The accessor root[accessors][ref] names, nullptr when `ref` is not a valid index of an object.
const json* accessor_at(const json& root, const json& ref);
// An accessor's format as glTF-Validator prints it: "{MAT4, FLOAT}", "{VEC4, normalized UNSIGNED_BYTE}".
std::string accessor_format(const json& accessor);
// One textureInfo of a material (core or extension): where it is, its texture index (nullopt: not
// an index) and the TEXCOORD set it samples (KHR_texture_transform's texCoord wins).
struct TextureBinding {
    std::string pointer;
    const json* info = nullptr;
    std::optional<std::size_t> texture;
    std::size_t set = 0;
};
std::vector<TextureBinding> texture_bindings(const json& material, const std::string& pointer);
// A primitive's attributes (an object) in the order the checks visit them: POSITION first, then
// by name. glTF-Validator visits them in file order, which the parsed JSON (sorted keys) does not
// keep; exporters write POSITION first, so the first attribute, the one others are compared with,
// is the same in nearly every file.
std::vector<json::const_iterator> attributes_in_order(const json& attributes);
// The parent of every node (the first node that lists it as a child), nullopt for a root.
std::vector<std::optional<std::size_t>> node_parents(const json& root);
// Whether a node object sets a transform other than the identity (matrix or TRS).
bool has_transform(const json& node);
// The number of JOINTS_n attributes of the mesh's primitives, summed (0: not a skinned mesh).
std::size_t joint_sets(const json& mesh);

// The shared state of one validation.
struct Context {
    Context(const json& r, Issues& i) : root(r), issues(i) {}
    const json& root;
    Issues& issues;
    bool glb = false;
    const std::span<const std::uint8_t>* bin = nullptr;  // the GLB BIN chunk (in the file's bytes)
    std::filesystem::path base_dir;                      // for relative URIs
    bool read_files = true;                              // external buffers and images are read
    // Resolved bytes of buffer i (validate_uris.cpp); nullopt when unavailable.
    std::vector<std::optional<std::vector<std::uint8_t>>> buffers;
    // Buffer views whose bytes are not the data (EXT_meshopt_compression: a fallback).
    std::vector<bool> compressed_view;
};

// Schema and types of the core glTF 2.0 objects and the extensions we know
// (validate_schema.cpp): TYPE_MISMATCH, ARRAY_TYPE_MISMATCH, UNDEFINED_PROPERTY, EMPTY_ENTITY,
// VALUE_NOT_IN_RANGE, VALUE_NOT_IN_LIST, VALUE_MULTIPLE_OF, PATTERN_MISMATCH,
// DUPLICATE_ELEMENTS, ONE_OF_MISMATCH, UNSATISFIED_DEPENDENCY, UNEXPECTED_PROPERTY,
// UNEXPECTED_EXTENSION_OBJECT, UNDECLARED_EXTENSION, NON_OBJECT_EXTRAS.
void check_schema(Context& ctx);
// Whether the validator knows the extension (validates its objects and their locations).
bool known_extension(std::string_view name);
// Extension declarations (validate_extensions.cpp).
void check_extensions(Context& ctx);
// Index references, the node graph, scenes, mesh primitives, materials against primitives,
// asset version (validate_references.cpp).
void check_references(Context& ctx);
// Skins and the nodes that use them (validate_skins.cpp): SKIN_IBM_INVALID_FORMAT,
// INVALID_IBM_ACCESSOR_COUNT, SKIN_NO_COMMON_ROOT, SKIN_SKELETON_INVALID, NODE_SKIN_NO_SCENE,
// NODE_SKIN_WITH_NON_SKINNED_MESH, NODE_SKINNED_MESH_WITHOUT_SKIN, NODE_SKINNED_MESH_LOCAL_TRANSFORMS,
// NODE_SKINNED_MESH_PARENT_TRANSFORMS, NODE_SKINNED_MESH_NON_ROOT.
void check_skins(Context& ctx);
// Animation channels and samplers against their targets and accessors (validate_animations.cpp):
// ANIMATION_CHANNEL_TARGET_NODE_MATRIX, _NODE_SKIN, _NODE_WEIGHTS_NO_MORPHS,
// ANIMATION_DUPLICATE_TARGETS, ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT, _TOO_FEW_ELEMENTS,
// ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT, _INVALID_COUNT.
void check_animations(Context& ctx);
// Rules across objects (validate_extension_rules.cpp): TEXTURE_INVALID_IMAGE_MIME_TYPE,
// MESH_PRIMITIVE_NO_TANGENT_SPACE, MESH_PRIMITIVE_GENERATED_TANGENT_SPACE (warning),
// KHR_LIGHTS_PUNCTUAL_LIGHT_SPOT_ANGLES, KHR_MATERIALS_VARIANTS_NON_UNIQUE_VARIANT,
// KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE, _TARGET_PATH.
void check_object_rules(Context& ctx);
// Objects nothing refers to (validate_unused.cpp): UNUSED_OBJECT (an Info).
void check_unused(Context& ctx);
// One image's encoded bytes and what the asset declares about them.
struct ImageFacts {
    std::size_t index = 0;
    const std::vector<std::uint8_t>& bytes;
    std::string declared;       // image.mimeType, "" when absent
    std::string uri;            // "" for a bufferView image
    std::string data_uri_type;  // the media type of a data: URI, "" otherwise
    bool webp_enabled = false;  // EXT_texture_webp in extensionsUsed
};
// The content against its declared type (magic bytes): IMAGE_UNRECOGNIZED_FORMAT,
// IMAGE_UNEXPECTED_EOS, IMAGE_MIME_TYPE_INVALID, INVALID_URI, IMAGE_NON_ENABLED_MIME_TYPE.
void check_image_content(const ImageFacts& image, Issues& issues);
// The dimensions in the header of an image whose content is `format` (validate_images.cpp):
// IMAGE_NPOT_DIMENSIONS (an Info), IMAGE_DATA_INVALID (a JPEG whose marker segments cannot be walked).
void check_image_data(const ImageFacts& image, const std::string& format, Issues& issues);
// The lower-case media type of a data: URI ("" for any other URI).
std::string data_uri_media_type(std::string_view uri);
// Buffer and image URIs, data URIs, GLB-stored data, image content (validate_uris.cpp).
// Fills ctx.buffers.
void check_uris(Context& ctx);

// One accessor's elements, wherever they live (the JSON and its buffers, or a tinygltf model after
// decoding): validate_accessor_data.cpp checks them.
struct AccessorView {
    std::size_t index = 0;
    int component_type = 0;
    std::uint32_t components = 0;  // per element
    bool normalized = false;
    std::uint64_t count = 0;
    const std::uint8_t* data = nullptr;           // the first element; nullptr: all zeros (no bufferView)
    std::uint64_t stride = 0;                     // bytes between elements
    std::uint32_t column_stride = 0;              // bytes between matrix columns (0: not a matrix)
    std::uint32_t rows = 0;                       // components per matrix column
    std::optional<std::vector<double>> min, max;  // declared bounds
    // Sparse substitution (element index -> its values), applied before the checks.
    std::vector<std::pair<std::uint64_t, std::vector<double>>> sparse;
    std::string pointer;  // "/accessors/N"
};

// What an accessor is used for, where the data checks need to know.
struct AccessorUse {
    enum class Kind {
        Indices,
        Normal,
        Tangent,
        Color,
        Weights,
        AnimationInput,
        AnimationRotation,
        InstanceRotation,
        InverseBindMatrices
    };
    Kind kind;
    std::size_t accessor = 0;
    std::string pointer;             // the property that names the accessor
    std::uint64_t vertex_count = 0;  // Indices: the primitive's vertex count
    bool cubic = false;              // AnimationRotation: CUBICSPLINE (in-tangent, value, out-tangent)
};

// Bounds, alignment and strides of buffer views and accessors, and per-use layout rules
// (validate_accessors.cpp). Needs ctx.buffers for nothing: it works on the declared sizes.
void check_accessor_layout(Context& ctx);
// Views of every accessor whose bytes the JSON and ctx.buffers give; accessors of compressed data
// (Draco, meshopt) are left out, `decoded` lists them (validate_decoded checks them after decoding).
std::vector<AccessorView> accessor_views(const Context& ctx, std::vector<std::size_t>* decoded = nullptr);
// The uses named in the JSON.
std::vector<AccessorUse> accessor_uses(const json& root);
// The data checks over `views` (validate_accessor_data.cpp): min/max against the data, NaN/Inf,
// index range and primitive restart, unit normals and tangents and their sign, colour range,
// negative weights, animation inputs and quaternion outputs, instancing rotations.
void check_accessor_data(const std::vector<AccessorView>& views, const std::vector<AccessorUse>& uses, Issues& issues);

// An inverse-bind-matrices accessor ({MAT4, FLOAT}; others are left to SKIN_IBM_INVALID_FORMAT):
// the last row of every matrix must be (0, 0, 0, 1): ACCESSOR_INVALID_IBM (validate_skin_data.cpp).
void check_inverse_bind_matrices(const AccessorView& v, const AccessorUse& u, Issues& issues);
// The skin influences of one primitive that a skinned node draws: JOINTS_n with WEIGHTS_n.
struct Influences {
    std::vector<std::size_t> joints, weights;  // accessor of set n (as many of each)
    std::vector<std::string> joints_pointer, weights_pointer;
    std::uint64_t max_joint = 0;  // the largest joint index the skins that draw it allow
    std::size_t skin = 0;         // the skin that sets max_joint (the one with the fewest joints)
};
// The influences of every primitive drawn by a node with a skin (JSON / loaded model).
std::vector<Influences> influences_of(const json& root);
std::vector<Influences> influences_of(const tinygltf::Model& model);
// Per vertex over all sets (validate_skin_data.cpp): ACCESSOR_JOINTS_INDEX_OOB,
// ACCESSOR_JOINTS_INDEX_DUPLICATE, ACCESSOR_JOINTS_USED_ZERO_WEIGHT, ACCESSOR_WEIGHTS_NON_NORMALIZED.
// Sets whose accessors `views` lacks (unreadable, or compressed and not decoded) are not checked.
void check_influences(const std::vector<AccessorView>& views, const std::vector<Influences>& influences,
                      Issues& issues);

// The passes in order (validate_asset.cpp), shared by compilation's checks and the validator's
// report (output/validation_report.cpp).
// Whether `bytes` is a .glb: its magic, else `name`'s extension.
bool is_glb(const std::vector<std::uint8_t>& bytes, const std::string& name);
// The JSON-level passes (GLB container, JSON, schema, extensions, references, layout). Returns
// the parsed root (null when the file is not readable JSON); `bin` receives a .glb's BIN chunk.
json json_passes(const std::vector<std::uint8_t>& bytes, bool glb, Issues& issues,
                 std::optional<std::span<const std::uint8_t>>& bin);
// The structural passes over a parsed root (schema, extensions, references, skins, animations,
// object rules, accessor layout).
void structure_passes(Context& ctx);
// Views of a loaded (and decoded) model's accessors, all or those `only` lists: the same data
// checks as the JSON path.
std::vector<AccessorView> model_views(const tinygltf::Model& m, const std::vector<std::size_t>* only);

}  // namespace verve::gl_asset_gen::validation
