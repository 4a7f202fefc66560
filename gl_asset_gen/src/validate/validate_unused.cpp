// UNUSED_OBJECT (an Info): top-level objects nothing refers to, animation samplers no channel
// reads, lights and material variants nothing names, and TEXCOORD_n sets no texture binding of the
// primitive's material samples. As in glTF-Validator, any reference counts, even one from an
// object that is itself unused (a mesh of a node outside every scene is used); nodes count as
// used when a scene lists them, a node has them as a child, a skin has them as a joint or an
// animation channel targets them (a skin's skeleton alone does not).
#include <map>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

// Collections inside root extensions: (extension, collection).
constexpr std::pair<const char*, const char*> kNested[] = {{"KHR_lights_punctual", "lights"},
                                                           {"KHR_materials_variants", "variants"}};
constexpr const char* kCollections[] = {"accessors", "buffers", "bufferViews", "cameras", "images",  "materials",
                                        "meshes",    "nodes",   "samplers",    "skins",   "textures"};

const json* nested_list(const json& root, const char* extension, const char* collection) {
    const json* ext = object_at(root, "extensions");
    const json* e = ext ? object_at(*ext, extension) : nullptr;
    return e ? array_at(*e, collection) : nullptr;
}

struct Usage {
    std::map<std::string, std::vector<bool>, std::less<>> used;  // collection -> per element

    explicit Usage(const json& root) {
        for (const char* c : kCollections) used[c].assign(collection_size(root, c), false);
        for (const auto& [e, c] : kNested) {
            const json* list = nested_list(root, e, c);
            used[c].assign(list ? list->size() : 0, false);
        }
    }
    void mark(std::string_view collection, const json& ref) {
        if (const auto i = as_index(ref)) mark_index(collection, *i);
    }
    void mark_index(std::string_view collection, std::size_t i) {
        const auto it = used.find(collection);
        if (it != used.end() && i < it->second.size()) it->second[i] = true;
    }
    void mark_key(std::string_view collection, const json& o, const char* key) {
        if (const auto it = o.find(key); it != o.end()) mark(collection, *it);
    }
    bool is_used(std::string_view collection, std::size_t i) const {
        const auto it = used.find(collection);
        return it != used.end() && i < it->second.size() && it->second[i];
    }
};

void mark_references(Usage& u, const json& root) {
    for_each_object(root, "scenes", [&](const json& s, const std::string&, std::size_t) {
        if (const json* n = array_at(s, "nodes")) {
            for (const auto& x : *n) u.mark("nodes", x);
        }
    });
    for_each_object(root, "nodes", [&](const json& n, const std::string&, std::size_t) {
        u.mark_key("cameras", n, "camera");
        u.mark_key("meshes", n, "mesh");
        u.mark_key("skins", n, "skin");
        if (const json* c = array_at(n, "children")) {
            for (const auto& x : *c) u.mark("nodes", x);
        }
        const json* ext = object_at(n, "extensions");
        if (!ext) return;
        if (const json* l = object_at(*ext, "KHR_lights_punctual")) u.mark_key("lights", *l, "light");
        if (const json* inst = object_at(*ext, "EXT_mesh_gpu_instancing")) {
            if (const json* a = object_at(*inst, "attributes")) {
                for (const auto& x : *a) u.mark("accessors", x);
            }
        }
    });
    for_each_object(root, "skins", [&](const json& s, const std::string&, std::size_t) {
        u.mark_key("accessors", s, "inverseBindMatrices");
        if (const json* j = array_at(s, "joints")) {
            for (const auto& x : *j) u.mark("nodes", x);
        }
    });
    for_each_object(root, "meshes", [&](const json& m, const std::string&, std::size_t) {
        const json* prims = array_at(m, "primitives");
        for (std::size_t k = 0; prims && k < prims->size(); ++k) {
            const json& prim = (*prims)[k];
            if (!prim.is_object()) continue;
            if (const json* a = object_at(prim, "attributes")) {
                for (const auto& x : *a) u.mark("accessors", x);
            }
            u.mark_key("accessors", prim, "indices");
            u.mark_key("materials", prim, "material");
            if (const json* t = array_at(prim, "targets")) {
                for (const auto& target : *t) {
                    if (!target.is_object()) continue;
                    for (const auto& x : target) u.mark("accessors", x);
                }
            }
            const json* ext = object_at(prim, "extensions");
            if (!ext) continue;
            if (const json* d = object_at(*ext, "KHR_draco_mesh_compression"))
                u.mark_key("bufferViews", *d, "bufferView");
            // Variant mappings count only where the root declares the variants (UNSATISFIED_DEPENDENCY otherwise).
            const json* v = object_at(*ext, "KHR_materials_variants");
            const json* maps =
                v && nested_list(root, "KHR_materials_variants", "variants") ? array_at(*v, "mappings") : nullptr;
            for (std::size_t i = 0; maps && i < maps->size(); ++i) {
                if (!(*maps)[i].is_object()) continue;
                u.mark_key("materials", (*maps)[i], "material");
                if (const json* vs = array_at((*maps)[i], "variants")) {
                    for (const auto& x : *vs) u.mark("variants", x);
                }
            }
        }
    });
    for_each_object(root, "materials", [&](const json& m, const std::string& p, std::size_t) {
        for (const auto& b : texture_bindings(m, p)) {
            if (b.texture) u.mark_index("textures", *b.texture);
        }
    });
    for_each_object(root, "textures", [&](const json& t, const std::string&, std::size_t) {
        u.mark_key("samplers", t, "sampler");
        u.mark_key("images", t, "source");
        if (const json* ext = object_at(t, "extensions")) {
            for (auto it = ext->begin(); it != ext->end(); ++it) {
                if (it->is_object()) u.mark_key("images", *it, "source");  // EXT_texture_webp, KHR_texture_basisu, ...
            }
        }
    });
    for_each_object(root, "images", [&](const json& im, const std::string&, std::size_t) {
        u.mark_key("bufferViews", im, "bufferView");
    });
    for_each_object(root, "accessors", [&](const json& a, const std::string&, std::size_t) {
        u.mark_key("bufferViews", a, "bufferView");
        if (const json* s = object_at(a, "sparse")) {
            if (const json* i = object_at(*s, "indices")) u.mark_key("bufferViews", *i, "bufferView");
            if (const json* v = object_at(*s, "values")) u.mark_key("bufferViews", *v, "bufferView");
        }
    });
    for_each_object(root, "bufferViews", [&](const json& v, const std::string&, std::size_t) {
        u.mark_key("buffers", v, "buffer");
        if (const json* ext = object_at(v, "extensions")) {
            for (const char* name : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
                if (const json* e = object_at(*ext, name)) u.mark_key("buffers", *e, "buffer");
            }
        }
    });
    for_each_object(root, "animations", [&](const json& a, const std::string&, std::size_t) {
        const json* samplers = array_at(a, "samplers");
        for (std::size_t s = 0; samplers && s < samplers->size(); ++s) {
            if (!(*samplers)[s].is_object()) continue;
            u.mark_key("accessors", (*samplers)[s], "input");
            u.mark_key("accessors", (*samplers)[s], "output");
        }
        if (const json* ch = array_at(a, "channels")) {
            for (const auto& c : *ch) {
                if (!c.is_object()) continue;
                if (const json* t = object_at(c, "target")) u.mark_key("nodes", *t, "node");
            }
        }
    });
}

// The TEXCOORD_n sets of a primitive that its material does not sample (only when the sets are
// TEXCOORD_0..k-1: MESH_PRIMITIVE_INDEXED_SEMANTIC_CONTINUITY reports the others).
void unused_texcoords(const json& root, Issues& issues) {
    for_each_object(root, "meshes", [&](const json& m, const std::string& p, std::size_t) {
        const json* prims = array_at(m, "primitives");
        for (std::size_t k = 0; prims && k < prims->size(); ++k) {
            const json& prim = (*prims)[k];
            const json* attrs = prim.is_object() ? object_at(prim, "attributes") : nullptr;
            if (!attrs) continue;
            std::size_t sets = 0;
            while (attrs->contains("TEXCOORD_" + std::to_string(sets))) ++sets;
            std::size_t named = 0;
            for (auto it = attrs->begin(); it != attrs->end(); ++it) named += it.key().rfind("TEXCOORD_", 0) == 0;
            if (sets == 0 || named != sets) continue;
            // The sets the primitive's material and its KHR_materials_variants materials sample; a
            // textureInfo's own texCoord counts besides KHR_texture_transform's.
            std::vector<bool> sampled(sets, false);
            auto sample = [&](const json& material_ref) {
                const auto mi = as_index(material_ref);
                const json* mat = mi ? element(root, "materials", *mi) : nullptr;
                for (const auto& b : mat ? texture_bindings(*mat, "") : std::vector<TextureBinding>()) {
                    if (b.set < sets) sampled[b.set] = true;
                    const std::size_t own = get_or(*b.info, "texCoord", std::size_t{0});
                    if (own < sets) sampled[own] = true;
                }
            };
            if (prim.contains("material")) sample(prim["material"]);
            const json* ext = object_at(prim, "extensions");
            const json* variants = ext ? object_at(*ext, "KHR_materials_variants") : nullptr;
            if (const json* maps = variants ? array_at(*variants, "mappings") : nullptr) {
                for (const auto& mapping : *maps) {
                    if (mapping.is_object() && mapping.contains("material")) sample(mapping["material"]);
                }
            }
            const std::string ap = child(child(child(p, "primitives"), k), "attributes");
            for (std::size_t s = 0; s < sets; ++s) {
                if (!sampled[s])
                    issues.add("UNUSED_OBJECT", child(ap, "TEXCOORD_" + std::to_string(s)),
                               "This object may be unused.");
            }
        }
    });
}

}  // namespace

void check_unused(Context& ctx) {
    const json& root = ctx.root;
    Usage u(root);
    mark_references(u, root);
    unused_texcoords(root, ctx.issues);
    for (const char* collection : kCollections) {
        const std::size_t n = collection_size(root, collection);
        for (std::size_t i = 0; i < n; ++i) {
            // Elements that are not objects are TYPE_MISMATCH, not objects that could be unused.
            if (element(root, collection, i) && !u.is_used(collection, i))
                ctx.issues.add("UNUSED_OBJECT", "/" + std::string(collection) + "/" + std::to_string(i),
                               "This object may be unused.");
        }
    }
    for (const auto& [name, collection] : kNested) {
        const json* list = nested_list(root, name, collection);
        for (std::size_t i = 0; list && i < list->size(); ++i) {
            if (!u.is_used(collection, i)) {
                ctx.issues.add("UNUSED_OBJECT",
                               "/extensions/" + std::string(name) + "/" + collection + "/" + std::to_string(i),
                               "This object may be unused.");
            }
        }
    }
    // Animation samplers no channel of their animation reads.
    for_each_object(root, "animations", [&](const json& a, const std::string& p, std::size_t) {
        const json* samplers = array_at(a, "samplers");
        if (!samplers) return;
        std::vector<bool> read(samplers->size(), false);
        if (const json* ch = array_at(a, "channels")) {
            for (const auto& c : *ch) {
                const auto s = c.is_object() && c.contains("sampler") ? as_index(c["sampler"]) : std::nullopt;
                if (s && *s < read.size()) read[*s] = true;
            }
        }
        for (std::size_t s = 0; s < read.size(); ++s) {
            if (!read[s]) ctx.issues.add("UNUSED_OBJECT", child(child(p, "samplers"), s), "This object may be unused.");
        }
    });
}

}  // namespace verve::gl_asset_gen::validation
