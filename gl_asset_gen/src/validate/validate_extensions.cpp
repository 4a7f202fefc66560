// Extension declarations: extensionsUsed and extensionsRequired against each other, the names'
// format, and the extensions the validator does not know (it cannot check their objects).
#include <algorithm>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

// VENDOR_name: an upper-case alphanumeric prefix, an underscore, a non-empty rest.
bool well_formed(const std::string& name) {
    const auto u = name.find('_');
    if (u == std::string::npos || u == 0 || u + 1 == name.size()) return false;
    return std::all_of(name.begin(), name.begin() + static_cast<std::ptrdiff_t>(u),
                       [](char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); });
}

// Extensions that change how core data is read: ignoring them gives wrong results.
bool must_be_required(const std::string& name) {
    return name == "KHR_mesh_quantization";
}

}  // namespace

void check_extensions(Context& ctx) {
    const json& root = ctx.root;
    if (!root.is_object()) return;
    std::vector<std::string> used, required;
    if (const auto u = root.find("extensionsUsed"); u != root.end() && u->is_array()) {
        for (const auto& e : *u) used.push_back(e.is_string() ? e.get<std::string>() : std::string());
    }
    if (const auto r = root.find("extensionsRequired"); r != root.end() && r->is_array()) {
        for (const auto& e : *r) required.push_back(e.is_string() ? e.get<std::string>() : std::string());
    }
    for (std::size_t i = 0; i < used.size(); ++i) {
        const std::string p = "/extensionsUsed/" + std::to_string(i);
        if (used[i].empty()) continue;
        if (!well_formed(used[i]))
            ctx.issues.add("INVALID_EXTENSION_NAME_FORMAT", p, "Extension name has invalid format.");
        if (!known_extension(used[i])) {
            ctx.issues.add("UNSUPPORTED_EXTENSION", p,
                           "Cannot validate an extension as it is not supported by the validator: '" + used[i] + "'.");
        }
        if (must_be_required(used[i]) && std::find(required.begin(), required.end(), used[i]) == required.end()) {
            ctx.issues.add("NON_REQUIRED_EXTENSION", p, "Extension '" + used[i] + "' cannot be optional.");
        }
    }
    for (std::size_t i = 0; i < required.size(); ++i) {
        if (required[i].empty()) continue;
        if (std::find(used.begin(), used.end(), required[i]) == used.end()) {
            ctx.issues.add("UNUSED_EXTENSION_REQUIRED", "/extensionsRequired/" + std::to_string(i),
                           "Unused extension '" + required[i] + "' cannot be required.");
        }
    }
}

}  // namespace verve::gl_asset_gen::validation
