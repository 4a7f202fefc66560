// Compilation's policy on validator Errors (validate.h): the code it reports under, and the Errors
// it tolerates because they change nothing it reads. Each tolerance names what the compiler does
// instead of reading the flawed property; docs/gl_asset_gen.md lists them.
#include <string>
#include <string_view>

#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {
namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
    return s.substr(0, prefix.size()) == prefix;
}
bool ends_with(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// "/nodes/12/children" -> {"nodes", "12", "children"} without allocating: token k of a pointer.
std::string_view token(std::string_view pointer, std::size_t k) {
    std::size_t at = 0;
    for (std::size_t i = 0; i <= k; ++i) {
        if (at >= pointer.size() || pointer[at] != '/') return {};
        const std::size_t next = pointer.find('/', at + 1);
        const std::string_view t = pointer.substr(at + 1, next == std::string_view::npos ? next : next - at - 1);
        if (i == k) return t;
        if (next == std::string_view::npos) return {};
        at = next;
    }
    return {};
}
std::size_t tokens(std::string_view pointer) {
    std::size_t n = 0;
    for (char c : pointer) n += c == '/';
    return n;
}
bool is_index(std::string_view t) {
    if (t.empty()) return false;
    for (char c : t) {
        if (c < '0' || c > '9') return false;
    }
    return true;
}

// The name of the extension object the pointer lies in ("/materials/0/extensions/KHR_x/y" ->
// "KHR_x"; the top-level "/extensions/KHR_x/..." too), "" when it lies in none.
std::string_view enclosing_extension(std::string_view pointer) {
    const std::size_t n = tokens(pointer);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        if (token(pointer, k) == "extensions") return token(pointer, k + 1);
    }
    return {};
}

// Codes that cannot change what the compiler reads wherever they occur.
const char* tolerated_everywhere(std::string_view code) {
    if (code == "MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS" || code == "ACCESSOR_MIN_MISMATCH" ||
        code == "ACCESSOR_MAX_MISMATCH" || code == "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND" ||
        code == "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND")
        return "the declared min/max are never read: bounds are computed from the data";
    if (code == "UNDECLARED_EXTENSION")
        return "an extension object is read or ignored by what gl_asset_gen supports, not by extensionsUsed";
    if (code == "UNUSED_EXTENSION_REQUIRED")
        return "a required extension is refused by name when unsupported, whether or not extensionsUsed "
               "lists it";
    if (code == "ACCESSOR_WEIGHTS_NON_NORMALIZED") return "skin baking divides each vertex's weights by their sum";
    if (code == "NODE_MATRIX_NON_TRS") return "a node's matrix is baked as it is (a shear included)";
    if (code == "BUFFER_VIEW_TARGET_OVERRIDE")
        return "bufferView.target is never read: each accessor is read for its use";
    if (code == "MESH_PRIMITIVE_NO_TANGENT_SPACE")
        return "the only tangent space the compiler needs (the core normal map's) is generated with "
               "MikkTSpace";
    if (code == "ACCESSOR_ANIMATION_INPUT_NEGATIVE" || code == "ACCESSOR_ANIMATION_INPUT_NON_INCREASING" ||
        code == "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION")
        return "animation data is not compiled (vmesh stores no animation; AnimationIgnored)";
    return nullptr;
}

// EMPTY_ENTITY on an array whose emptiness the compiler reads as "none": a node's children, a
// scene's nodes, a top-level collection, the extension lists, a mesh's primitives or a
// primitive's morph targets. (Not a skin's joints nor a primitive's attributes: there an empty
// entity is a different model.)
bool empty_means_none(std::string_view p) {
    const std::size_t n = tokens(p);
    if (n == 1) return true;  // "/nodes", "/extensionsUsed", ...
    const std::string_view top = token(p, 0);
    if (n == 3 && is_index(token(p, 1))) {
        const std::string_view last = token(p, 2);
        return (top == "nodes" && last == "children") || (top == "scenes" && last == "nodes") ||
               (top == "meshes" && last == "primitives");
    }
    return n == 5 && top == "meshes" && token(p, 2) == "primitives" && token(p, 4) == "targets";
}

}  // namespace

std::string compile_code(const diag::Diagnostic& d) {
    const std::string& p = d.pointer;
    if (d.code == "UNRESOLVED_REFERENCE") {
        if (starts_with(p, "/materials/") && ends_with(p, "/index")) return "BadTexIndex";
        if (starts_with(p, "/textures/") && (ends_with(p, "/source") || ends_with(p, "/sampler"))) return "BadTexIndex";
    }
    if (d.code == "MESH_PRIMITIVE_TOO_FEW_TEXCOORDS") return "MissingTexCoord";
    if (d.code == "VALUE_NOT_IN_RANGE" && starts_with(p, "/nodes/") &&
        (p.find("/matrix/") != std::string::npos || p.find("/translation/") != std::string::npos ||
         p.find("/rotation/") != std::string::npos || p.find("/scale/") != std::string::npos)) {
        return "NonFiniteTransform";
    }
    return d.code;
}

const char* tolerance_reason(const diag::Diagnostic& d) {
    if (const char* why = tolerated_everywhere(d.code)) return why;
    const std::string_view p = d.pointer;
    if (d.code == "EMPTY_ENTITY" && empty_means_none(p)) return "an empty array is read as none";
    // Whole parts of a glTF the compiler never reads. An unreadable one that tinygltf trips over
    // still fails the load (GltfParseError).
    if (starts_with(p, "/cameras/") || p == "/cameras" || (starts_with(p, "/nodes/") && ends_with(p, "/camera")))
        return "cameras are not compiled (vmesh stores none)";
    if (starts_with(p, "/animations/") || p == "/animations")
        return "animations are not compiled (vmesh stores none; AnimationIgnored)";
    if (d.code == "NON_OBJECT_EXTRAS" && !starts_with(p, "/meshes/"))
        return "extras are read only for a mesh's targetNames";
    const std::string_view ext = enclosing_extension(p);
    if (!ext.empty() && !extension_supported(ext))
        return "the compiler does not read this extension (a required one is refused by name)";
    return nullptr;
}

bool compile_tolerates(std::string_view code) {
    return tolerated_everywhere(code) != nullptr;
}

bool to_compile_diagnostic(diag::Diagnostic& d, bool strict) {
    if (const char* why = tolerance_reason(d)) {
        if (!strict) {
            d.severity = diag::Severity::Warning;
            d.message += std::string(" (") + kToleratedMarker + ": " + why + "; --strict refuses it)";
            return false;
        }
    }
    d.code = compile_code(d);
    return true;
}

}  // namespace verve::gl_asset_gen
