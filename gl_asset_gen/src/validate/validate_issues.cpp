// The issue catalogue (glTF-Validator's codes and severities, docs/gl_asset_gen.md lists the ones
// we emit), the collector, and small JSON helpers every check uses.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "validate_internal.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {
namespace validation {
namespace {

using diag::Severity;
constexpr Severity E = Severity::Error, W = Severity::Warning, I = Severity::Info;

struct CodeInfo {
    std::string_view code;
    Severity severity;
};

// Every code the validator can report, with glTF-Validator's severity. Sorted by code.
constexpr std::array kCatalogue = {
    CodeInfo{"ACCESSOR_ANIMATION_INPUT_NEGATIVE", E},
    CodeInfo{"ACCESSOR_ANIMATION_INPUT_NON_INCREASING", E},
    CodeInfo{"ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION", E},
    CodeInfo{"ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", E},
    CodeInfo{"ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND", E},
    CodeInfo{"ACCESSOR_INDEX_OOB", E},
    CodeInfo{"ACCESSOR_INDEX_PRIMITIVE_RESTART", E},
    CodeInfo{"ACCESSOR_INVALID_FLOAT", E},
    CodeInfo{"ACCESSOR_INVALID_IBM", E},
    CodeInfo{"ACCESSOR_INVALID_SIGN", E},
    CodeInfo{"ACCESSOR_JOINTS_INDEX_DUPLICATE", E},
    CodeInfo{"ACCESSOR_JOINTS_INDEX_OOB", E},
    CodeInfo{"ACCESSOR_JOINTS_USED_ZERO_WEIGHT", W},
    CodeInfo{"ACCESSOR_MATRIX_ALIGNMENT", E},
    CodeInfo{"ACCESSOR_MAX_MISMATCH", E},
    CodeInfo{"ACCESSOR_MIN_MISMATCH", E},
    CodeInfo{"ACCESSOR_NON_CLAMPED", E},
    CodeInfo{"ACCESSOR_NORMALIZED_INVALID", E},
    CodeInfo{"ACCESSOR_OFFSET_ALIGNMENT", E},
    CodeInfo{"ACCESSOR_SMALL_BYTESTRIDE", E},
    CodeInfo{"ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", E},
    CodeInfo{"ACCESSOR_SPARSE_INDEX_OOB", E},
    CodeInfo{"ACCESSOR_SPARSE_INDICES_NON_INCREASING", E},
    CodeInfo{"ACCESSOR_TOO_LONG", E},
    CodeInfo{"ACCESSOR_TOTAL_OFFSET_ALIGNMENT", E},
    CodeInfo{"ACCESSOR_VECTOR3_NON_UNIT", E},
    CodeInfo{"ACCESSOR_WEIGHTS_NEGATIVE", E},
    CodeInfo{"ACCESSOR_WEIGHTS_NON_NORMALIZED", E},
    CodeInfo{"ANIMATION_CHANNEL_TARGET_NODE_MATRIX", E},
    CodeInfo{"ANIMATION_CHANNEL_TARGET_NODE_SKIN", W},
    CodeInfo{"ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS", E},
    CodeInfo{"ANIMATION_DUPLICATE_TARGETS", E},
    CodeInfo{"ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", E},
    CodeInfo{"ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", E},
    CodeInfo{"ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", E},
    CodeInfo{"ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", E},
    CodeInfo{"ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", E},
    CodeInfo{"ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", E},
    CodeInfo{"ARRAY_LENGTH_NOT_IN_LIST", E},
    CodeInfo{"ARRAY_TYPE_MISMATCH", E},
    CodeInfo{"ASSET_MIN_VERSION_GREATER_THAN_VERSION", E},
    CodeInfo{"BUFFER_BYTE_LENGTH_MISMATCH", E},
    CodeInfo{"BUFFER_DATA_URI_MIME_TYPE_INVALID", E},
    CodeInfo{"BUFFER_GLB_CHUNK_TOO_BIG", W},
    CodeInfo{"BUFFER_MISSING_GLB_DATA", E},
    CodeInfo{"BUFFER_VIEW_INVALID_BYTE_STRIDE", E},
    CodeInfo{"BUFFER_VIEW_TARGET_OVERRIDE", E},
    CodeInfo{"BUFFER_VIEW_TOO_BIG_BYTE_STRIDE", E},
    CodeInfo{"BUFFER_VIEW_TOO_LONG", E},
    CodeInfo{"CAMERA_XMAG_YMAG_ZERO", E},
    CodeInfo{"CAMERA_ZFAR_LEQUAL_ZNEAR", E},
    CodeInfo{"DATA_URI_GLB", W},
    CodeInfo{"DUPLICATE_ELEMENTS", E},
    CodeInfo{"EMPTY_ENTITY", E},
    CodeInfo{"GLB_CHUNK_LENGTH_UNALIGNED", E},
    CodeInfo{"GLB_CHUNK_TOO_BIG", E},
    CodeInfo{"GLB_DUPLICATE_CHUNK", E},
    CodeInfo{"GLB_EMPTY_BIN_CHUNK", I},
    CodeInfo{"GLB_EMPTY_CHUNK", E},
    CodeInfo{"GLB_EXTRA_DATA", W},
    CodeInfo{"GLB_INVALID_MAGIC", E},
    CodeInfo{"GLB_INVALID_VERSION", E},
    CodeInfo{"GLB_LENGTH_MISMATCH", E},
    CodeInfo{"GLB_LENGTH_TOO_SMALL", E},
    CodeInfo{"GLB_UNEXPECTED_BIN_CHUNK", E},
    CodeInfo{"GLB_UNEXPECTED_END_OF_CHUNK_DATA", E},
    CodeInfo{"GLB_UNEXPECTED_END_OF_CHUNK_HEADER", E},
    CodeInfo{"GLB_UNEXPECTED_END_OF_HEADER", E},
    CodeInfo{"GLB_UNEXPECTED_FIRST_CHUNK", E},
    CodeInfo{"GLB_UNKNOWN_CHUNK_TYPE", W},
    CodeInfo{"IMAGE_BUFFER_VIEW_WITH_BYTESTRIDE", E},
    CodeInfo{"IMAGE_DATA_INVALID", E},
    CodeInfo{"IMAGE_MIME_TYPE_INVALID", E},
    CodeInfo{"IMAGE_NON_ENABLED_MIME_TYPE", E},
    CodeInfo{"IMAGE_NPOT_DIMENSIONS", I},
    CodeInfo{"IMAGE_UNEXPECTED_EOS", E},
    CodeInfo{"IMAGE_UNRECOGNIZED_FORMAT", W},
    CodeInfo{"INVALID_EXTENSION_NAME_FORMAT", W},
    CodeInfo{"INVALID_IBM_ACCESSOR_COUNT", E},
    CodeInfo{"INVALID_JSON", E},
    CodeInfo{"INVALID_URI", E},
    CodeInfo{"IO_ERROR", E},
    CodeInfo{"KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE", E},
    CodeInfo{"KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_PATH", E},
    CodeInfo{"KHR_LIGHTS_PUNCTUAL_LIGHT_SPOT_ANGLES", E},
    CodeInfo{"KHR_MATERIALS_VARIANTS_NON_UNIQUE_VARIANT", E},
    CodeInfo{"MATERIAL_ALPHA_CUTOFF_INVALID_MODE", W},
    CodeInfo{"MESH_INVALID_WEIGHTS_COUNT", E},
    CodeInfo{"MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT", E},
    CodeInfo{"MESH_PRIMITIVE_ACCESSOR_UNALIGNED", E},
    CodeInfo{"MESH_PRIMITIVE_ACCESSOR_WITHOUT_BYTESTRIDE", E},
    CodeInfo{"MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", E},
    CodeInfo{"MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_UNSIGNED_INT", E},
    CodeInfo{"MESH_PRIMITIVE_GENERATED_TANGENT_SPACE", W},
    CodeInfo{"MESH_PRIMITIVE_INDEXED_SEMANTIC_CONTINUITY", E},
    CodeInfo{"MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT", E},
    CodeInfo{"MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE", E},
    CodeInfo{"MESH_PRIMITIVE_INVALID_ATTRIBUTE", E},
    CodeInfo{"MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH", E},
    CodeInfo{"MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", E},
    CodeInfo{"MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR", E},
    CodeInfo{"MESH_PRIMITIVE_NO_POSITION", W},
    CodeInfo{"MESH_PRIMITIVE_NO_TANGENT_SPACE", E},
    CodeInfo{"MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", E},
    CodeInfo{"MESH_PRIMITIVE_TANGENT_WITHOUT_NORMAL", W},
    CodeInfo{"MESH_PRIMITIVE_TOO_FEW_TEXCOORDS", E},
    CodeInfo{"MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", E},
    CodeInfo{"NODE_EMPTY", I},
    CodeInfo{"NODE_LOOP", E},
    CodeInfo{"NODE_MATRIX_DEFAULT", I},
    CodeInfo{"NODE_MATRIX_NON_TRS", E},
    CodeInfo{"NODE_MATRIX_TRS", E},
    CodeInfo{"NODE_PARENT_OVERRIDE", E},
    CodeInfo{"NODE_SKINNED_MESH_LOCAL_TRANSFORMS", W},
    CodeInfo{"NODE_SKINNED_MESH_NON_ROOT", I},
    CodeInfo{"NODE_SKINNED_MESH_PARENT_TRANSFORMS", W},
    CodeInfo{"NODE_SKINNED_MESH_WITHOUT_SKIN", W},
    CodeInfo{"NODE_SKIN_NO_SCENE", E},
    CodeInfo{"NODE_SKIN_WITH_NON_SKINNED_MESH", E},
    CodeInfo{"NODE_WEIGHTS_INVALID", E},
    CodeInfo{"NON_OBJECT_EXTRAS", I},
    CodeInfo{"NON_RELATIVE_URI", W},
    CodeInfo{"NON_REQUIRED_EXTENSION", E},
    CodeInfo{"ONE_OF_MISMATCH", E},
    CodeInfo{"PATTERN_MISMATCH", E},
    CodeInfo{"ROTATION_NON_UNIT", E},
    CodeInfo{"SCENE_NON_ROOT_NODE", E},
    CodeInfo{"SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE", E},
    CodeInfo{"SKIN_IBM_INVALID_FORMAT", E},
    CodeInfo{"SKIN_NO_COMMON_ROOT", E},
    CodeInfo{"SKIN_SKELETON_INVALID", E},
    CodeInfo{"TEXTURE_INVALID_IMAGE_MIME_TYPE", E},
    CodeInfo{"TYPE_MISMATCH", E},
    CodeInfo{"UNDECLARED_EXTENSION", E},
    CodeInfo{"UNDEFINED_PROPERTY", E},
    CodeInfo{"UNEXPECTED_EXTENSION_OBJECT", E},
    CodeInfo{"UNEXPECTED_PROPERTY", W},
    CodeInfo{"UNKNOWN_ASSET_MAJOR_VERSION", E},
    CodeInfo{"UNKNOWN_ASSET_MINOR_VERSION", W},
    CodeInfo{"UNRESOLVED_REFERENCE", E},
    CodeInfo{"UNSATISFIED_DEPENDENCY", E},
    CodeInfo{"UNSUPPORTED_EXTENSION", I},
    CodeInfo{"UNUSED_EXTENSION_REQUIRED", E},
    CodeInfo{"UNUSED_OBJECT", I},
    CodeInfo{"URI_GLB", I},
    CodeInfo{"VALUE_MULTIPLE_OF", E},
    CodeInfo{"VALUE_NOT_IN_LIST", W},
    CodeInfo{"VALUE_NOT_IN_RANGE", E},
};

// Pointers and messages quote the input, which need not be UTF-8; reports are JSON, which must
// be: every byte of a broken sequence becomes '?'.
std::string utf8_safe(std::string s) {
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
        bool ok = n != 0 && i + n <= s.size();
        for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
        if (!ok) {
            s[i++] = '?';
            continue;
        }
        i += n;
    }
    return s;
}

}  // namespace

diag::Severity severity_of(std::string_view code) {
    for (const auto& c : kCatalogue) {
        if (c.code == code) return c.severity;
    }
    return Severity::Error;
}

void Issues::add(std::string_view code, std::string pointer, std::string message) {
    list_.push_back(diag::Diagnostic{std::string(code), severity_of(code), file_, utf8_safe(std::move(pointer)),
                                     std::nullopt, utf8_safe(std::move(message))});
}

void Issues::at_offset(std::string_view code, std::uint64_t offset, std::string message) {
    list_.push_back(
        diag::Diagnostic{std::string(code), severity_of(code), file_, "", offset, utf8_safe(std::move(message))});
}

bool Issues::has_errors() const {
    return std::any_of(list_.begin(), list_.end(),
                       [](const diag::Diagnostic& d) { return d.severity == Severity::Error; });
}

std::string child(const std::string& pointer, std::string_view token) {
    return pointer + "/" + diag::pointer_token(token);
}

std::string child(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
}

std::string show(const json& v) {
    if (v.is_string()) return "'" + v.get<std::string>() + "'";
    if (v.is_array()) return v.empty() ? "[]" : "[...]";
    if (v.is_object()) return v.empty() ? "{}" : "{...}";
    return v.dump();
}

std::optional<std::size_t> as_index(const json& v) {
    if (v.is_number_unsigned()) return v.get<std::size_t>();
    if (v.is_number_integer())
        return v.get<std::int64_t>() >= 0 ? std::optional<std::size_t>(v.get<std::int64_t>()) : std::nullopt;
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (d >= 0 && d < 9e15 && std::floor(d) == d) return static_cast<std::size_t>(d);
    }
    return std::nullopt;
}

std::size_t collection_size(const json& root, std::string_view collection) {
    const auto it = root.find(collection);
    return it != root.end() && it->is_array() ? it->size() : 0;
}

const json* element(const json& root, std::string_view collection, std::size_t index) {
    const auto it = root.find(collection);
    if (it == root.end() || !it->is_array() || index >= it->size()) return nullptr;
    const json& e = (*it)[index];
    return e.is_object() ? &e : nullptr;
}

const json* array_at(const json& o, std::string_view key) {
    const auto it = o.find(key);
    return it != o.end() && it->is_array() ? &*it : nullptr;
}

const json* object_at(const json& o, std::string_view key) {
    const auto it = o.find(key);
    return it != o.end() && it->is_object() ? &*it : nullptr;
}

const json* accessor_at(const json& root, const json& ref) {
    const auto i = as_index(ref);
    return i ? element(root, "accessors", *i) : nullptr;
}

std::string accessor_format(const json& a) {
    const long ct = get_or(a, "componentType", 0L);
    const char* name = ct == 5120   ? "BYTE"
                       : ct == 5121 ? "UNSIGNED_BYTE"
                       : ct == 5122 ? "SHORT"
                       : ct == 5123 ? "UNSIGNED_SHORT"
                       : ct == 5125 ? "UNSIGNED_INT"
                       : ct == 5126 ? "FLOAT"
                                    : "?";
    return "{" + get_or(a, "type", std::string("?")) + ", " + (get_or(a, "normalized", false) ? "normalized " : "") +
           name + "}";
}

std::vector<json::const_iterator> attributes_in_order(const json& attributes) {
    std::vector<json::const_iterator> out;
    if (!attributes.is_object()) return out;
    const auto position = attributes.find("POSITION");
    if (position != attributes.end()) out.push_back(position);
    for (auto it = attributes.begin(); it != attributes.end(); ++it) {
        if (it != position) out.push_back(it);
    }
    return out;
}

}  // namespace validation

std::vector<std::string_view> validator_codes() {
    std::vector<std::string_view> out;
    for (const auto& c : validation::kCatalogue) out.push_back(c.code);
    return out;
}

}  // namespace verve::gl_asset_gen
