// Rules across objects that glTF-Validator checks after the schema (validate_internal.h,
// check_object_rules): texture sources against their image's MIME type, the tangent space a
// material needs, and the per-extension rules of KHR_lights_punctual, KHR_materials_variants and
// KHR_animation_pointer.
#include <cmath>
#include <set>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

std::optional<double> number_at(const json& o, std::string_view key) {
    const auto it = o.find(key);
    if (it == o.end() || !it->is_number()) return std::nullopt;
    return it->get<double>();
}

// The MIME type of image `i` as the asset states it: its mimeType, else its data: URI's media type;
// "" when neither says (an external file: the content decides, which this structural pass does
// not read).
std::string image_mime_type(const json& root, std::size_t i) {
    const json* image = element(root, "images", i);
    if (!image) return {};
    const std::string declared = get_or(*image, "mimeType", std::string());
    if (!declared.empty()) return declared;
    return data_uri_media_type(get_or(*image, "uri", std::string()));
}

std::string quoted_list(std::initializer_list<const char*> types) {
    std::string out;
    for (const char* t : types) out += (out.empty() ? "'" : ", '") + std::string(t) + "'";
    return out;
}

// TEXTURE_INVALID_IMAGE_MIME_TYPE: a core source must be PNG or JPEG, an extension's source of its
// own type.
void texture_sources(Context& ctx) {
    for_each_object(ctx.root, "textures", [&](const json& t, const std::string& p, std::size_t) {
        auto check = [&](const json& owner, const std::string& owner_pointer,
                         std::initializer_list<const char*> allowed) {
            const auto src = owner.find("source");
            if (src == owner.end()) return;
            const auto index = as_index(*src);
            if (!index || !element(ctx.root, "images", *index)) return;  // UNRESOLVED_REFERENCE
            const std::string mime = image_mime_type(ctx.root, *index);
            if (mime.empty()) return;
            for (const char* a : allowed) {
                if (mime == a) return;
            }
            ctx.issues.add("TEXTURE_INVALID_IMAGE_MIME_TYPE", child(owner_pointer, "source"),
                           "Invalid MIME type '" + mime + "' for the texture source. Valid MIME types are (" +
                               quoted_list(allowed) + ").");
        };
        check(t, p, {"image/jpeg", "image/png"});
        const json* ext = object_at(t, "extensions");
        if (!ext) return;
        const std::string ep = child(p, "extensions");
        if (const json* e = object_at(*ext, "EXT_texture_webp"))
            check(*e, child(ep, "EXT_texture_webp"), {"image/webp"});
        if (const json* e = object_at(*ext, "KHR_texture_basisu"))
            check(*e, child(ep, "KHR_texture_basisu"), {"image/ktx2"});
        if (const json* e = object_at(*ext, "EXT_texture_avif"))
            check(*e, child(ep, "EXT_texture_avif"), {"image/avif"});
    });
}

// MESH_PRIMITIVE_NO_TANGENT_SPACE / _GENERATED_TANGENT_SPACE: a material with a normal map, a
// clearcoat normal map or anisotropy needs NORMAL and TANGENT; without them a normal map lets a
// runtime generate the tangents (a warning), otherwise nothing can (an error).
void tangent_spaces(Context& ctx) {
    for_each_object(ctx.root, "meshes", [&](const json& mesh, const std::string& mp, std::size_t) {
        const json* prims = array_at(mesh, "primitives");
        if (!prims) return;
        for (std::size_t k = 0; k < prims->size(); ++k) {
            const json& prim = (*prims)[k];
            if (!prim.is_object() || !prim.contains("material")) continue;
            const auto mi = as_index(prim["material"]);
            const json* m = mi ? element(ctx.root, "materials", *mi) : nullptr;
            const json* attrs = object_at(prim, "attributes");
            if (!m || !attrs) continue;
            const json* ext = object_at(*m, "extensions");
            const json* clearcoat = ext ? object_at(*ext, "KHR_materials_clearcoat") : nullptr;
            const bool normal_map = object_at(*m, "normalTexture") != nullptr;
            const bool needs = normal_map || (clearcoat && object_at(*clearcoat, "clearcoatNormalTexture")) ||
                               (ext && object_at(*ext, "KHR_materials_anisotropy"));
            if (!needs || (attrs->contains("NORMAL") && attrs->contains("TANGENT"))) continue;
            const std::string p = child(child(child(mp, "primitives"), k), "material");
            if (normal_map) {
                ctx.issues.add("MESH_PRIMITIVE_GENERATED_TANGENT_SPACE", p,
                               "Material requires a tangent space but the mesh primitive does not provide it. "
                               "Runtime-generated tangent space may be non-portable across implementations.");
            } else {
                ctx.issues.add("MESH_PRIMITIVE_NO_TANGENT_SPACE", p,
                               "Material requires a tangent space but the mesh primitive does not provide it and "
                               "the material does not contain a normal map to generate it.");
            }
        }
    });
}

// KHR_LIGHTS_PUNCTUAL_LIGHT_SPOT_ANGLES: outerConeAngle must exceed innerConeAngle (defaults 0, pi/4).
void spot_lights(Context& ctx) {
    const json* ext = object_at(ctx.root, "extensions");
    const json* lp = ext ? object_at(*ext, "KHR_lights_punctual") : nullptr;
    const json* lights = lp ? array_at(*lp, "lights") : nullptr;
    if (!lights) return;
    for (std::size_t i = 0; i < lights->size(); ++i) {
        const json* spot = (*lights)[i].is_object() ? object_at((*lights)[i], "spot") : nullptr;
        if (!spot) continue;
        const double inner = number_at(*spot, "innerConeAngle").value_or(0.0);
        const double outer = number_at(*spot, "outerConeAngle").value_or(M_PI / 4);
        if (outer > inner) continue;
        const auto show_number = [](double d) { return show(json(d)); };
        ctx.issues.add("KHR_LIGHTS_PUNCTUAL_LIGHT_SPOT_ANGLES",
                       "/extensions/KHR_lights_punctual/lights/" + std::to_string(i) + "/spot/outerConeAngle",
                       "outerConeAngle (" + show_number(outer) + ") is less than or equal to innerConeAngle (" +
                           show_number(inner) + ").");
    }
}

// KHR_MATERIALS_VARIANTS_NON_UNIQUE_VARIANT: a variant named by two mappings of one primitive.
void variant_mappings(Context& ctx) {
    for_each_object(ctx.root, "meshes", [&](const json& mesh, const std::string& mp, std::size_t) {
        const json* prims = array_at(mesh, "primitives");
        if (!prims) return;
        for (std::size_t k = 0; k < prims->size(); ++k) {
            const json* ext = (*prims)[k].is_object() ? object_at((*prims)[k], "extensions") : nullptr;
            const json* mv = ext ? object_at(*ext, "KHR_materials_variants") : nullptr;
            const json* mappings = mv ? array_at(*mv, "mappings") : nullptr;
            if (!mappings) continue;
            const std::string base =
                child(child(child(mp, "primitives"), k), "extensions") + "/KHR_materials_variants/mappings";
            std::set<std::size_t> seen;
            for (std::size_t m = 0; m < mappings->size(); ++m) {
                const json* variants = (*mappings)[m].is_object() ? array_at((*mappings)[m], "variants") : nullptr;
                if (!variants) continue;
                for (std::size_t v = 0; v < variants->size(); ++v) {
                    const auto index = as_index((*variants)[v]);
                    if (index && !seen.insert(*index).second) {
                        ctx.issues.add("KHR_MATERIALS_VARIANTS_NON_UNIQUE_VARIANT",
                                       child(child(child(base, m), "variants"), v),
                                       "This variant is used more than once for this mesh primitive.");
                    }
                }
            }
        }
    });
}

// KHR_animation_pointer on a channel target: the target names no node and its path is "pointer".
void animation_pointers(Context& ctx) {
    for_each_object(ctx.root, "animations", [&](const json& anim, const std::string& ap, std::size_t) {
        const json* channels = array_at(anim, "channels");
        if (!channels) return;
        for (std::size_t c = 0; c < channels->size(); ++c) {
            const json* target = (*channels)[c].is_object() ? object_at((*channels)[c], "target") : nullptr;
            const json* ext = target ? object_at(*target, "extensions") : nullptr;
            if (!ext || !object_at(*ext, "KHR_animation_pointer")) continue;
            const std::string p = child(child(ap, "channels"), c) + "/target/extensions/KHR_animation_pointer";
            if (target->contains("node")) {
                ctx.issues.add("KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE", p,
                               "This extension requires the animation channel target node to be undefined.");
            }
            const auto path = target->find("path");
            if (path != target->end() && path->is_string() && *path != "pointer") {
                ctx.issues.add("KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_PATH", p,
                               "This extension requires the animation channel target path to be 'pointer'. Found '" +
                                   path->get<std::string>() + "' instead.");
            }
        }
    });
}

}  // namespace

void check_object_rules(Context& ctx) {
    if (!ctx.root.is_object()) return;
    texture_sources(ctx);
    tangent_spaces(ctx);
    spot_lights(ctx);
    variant_mappings(ctx);
    animation_pointers(ctx);
}

}  // namespace verve::gl_asset_gen::validation
