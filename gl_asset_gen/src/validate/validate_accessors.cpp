// Buffer views and accessors against each other (glTF 2.0 sections 3.6.2 and 3.6.3): bounds,
// alignment, strides, the layout rules of each use, and the element views the data checks read.
#include <map>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

std::uint32_t component_bytes(long ct) {
    switch (ct) {
        case 5120:
        case 5121: return 1;
        case 5122:
        case 5123: return 2;
        case 5125:
        case 5126: return 4;
        default: return 0;
    }
}

std::uint32_t type_components(const std::string& t) {
    if (t == "SCALAR") return 1;
    if (t == "VEC2") return 2;
    if (t == "VEC3") return 3;
    if (t == "VEC4" || t == "MAT2") return 4;
    if (t == "MAT3") return 9;
    if (t == "MAT4") return 16;
    return 0;
}

std::uint64_t get_u(const json& o, const char* key, std::uint64_t fallback = 0) {
    const auto it = o.find(key);
    if (it == o.end()) return fallback;
    return as_index(*it).value_or(fallback);
}

// Layout of one accessor element: bytes, and the matrix column stride (columns start at 4-byte
// boundaries, glTF 2.0 section 3.6.2.4).
struct ElementLayout {
    std::uint32_t bytes = 0, column_stride = 0, rows = 0;
    std::uint32_t last = 0;  // bytes the last element needs: its last column has no padding
};

ElementLayout element_layout(const std::string& type, std::uint32_t comp) {
    ElementLayout l;
    const std::uint32_t rows = type == "MAT2" ? 2 : type == "MAT3" ? 3 : type == "MAT4" ? 4 : 0;
    if (rows == 0) {
        l.bytes = type_components(type) * comp;
        l.last = l.bytes;
        return l;
    }
    l.rows = rows;
    l.column_stride = (rows * comp + 3) / 4 * 4;
    l.bytes = l.column_stride * rows;
    l.last = l.column_stride * (rows - 1) + rows * comp;
    return l;
}

// f(object, "/collection/i/member/k") for every object of the `member` array of every object of
// root[collection]: each mesh's primitives, each animation's samplers.
template <class F>
void for_each_nested(const json& root, std::string_view collection, std::string_view member, F&& f) {
    for_each_object(root, collection, [&](const json& outer, const std::string& op, std::size_t) {
        const json* list = array_at(outer, member);
        for (std::size_t k = 0; list && k < list->size(); ++k) {
            if ((*list)[k].is_object()) f((*list)[k], child(child(op, member), k));
        }
    });
}

template <class F>
void for_each_primitive(const json& root, F&& f) {
    for_each_nested(root, "meshes", "primitives", f);
}

template <class F>
void for_each_sampler(const json& root, F&& f) {
    for_each_nested(root, "animations", "samplers", f);
}

}  // namespace

void check_accessor_layout(Context& ctx) {
    const json& root = ctx.root;
    if (!root.is_object()) return;
    const std::size_t nviews = collection_size(root, "bufferViews");
    ctx.compressed_view.assign(nviews, false);
    for (std::size_t v = 0; v < nviews; ++v) {
        const json* view = element(root, "bufferViews", v);
        if (!view) continue;
        const std::string p = "/bufferViews/" + std::to_string(v);
        if (const auto e = view->find("extensions"); e != view->end() && e->is_object()) {
            ctx.compressed_view[v] = e->contains("EXT_meshopt_compression") || e->contains("KHR_meshopt_compression");
        }
        const std::size_t b = view->contains("buffer") ? as_index((*view)["buffer"]).value_or(SIZE_MAX) : SIZE_MAX;
        const json* buffer = element(root, "buffers", b);
        const std::uint64_t offset = get_u(*view, "byteOffset"), length = get_u(*view, "byteLength");
        if (buffer && buffer->contains("byteLength") && view->contains("byteLength")) {
            const std::uint64_t size = get_u(*buffer, "byteLength");
            if (offset + length > size) {
                ctx.issues.add("BUFFER_VIEW_TOO_LONG", child(p, offset >= size ? "byteOffset" : "byteLength"),
                               "BufferView does not fit buffer (" + std::to_string(b) + ") byteLength (" +
                                   std::to_string(size) + ").");
            }
        }
        if (view->contains("byteStride")) {
            const std::uint64_t stride = get_u(*view, "byteStride");
            if (view->contains("byteLength") && stride > length) {
                ctx.issues.add("BUFFER_VIEW_TOO_BIG_BYTE_STRIDE", child(p, "byteStride"),
                               "Buffer view's byteStride (" + std::to_string(stride) +
                                   ") is greater than byteLength (" + std::to_string(length) + ").");
            }
            if (get_u(*view, "target") == 34963) {
                ctx.issues.add("BUFFER_VIEW_INVALID_BYTE_STRIDE", child(p, "byteStride"),
                               "Only buffer views with raw vertex data can have byteStride.");
            }
        }
    }
    const std::size_t nacc = collection_size(root, "accessors");
    for (std::size_t a = 0; a < nacc; ++a) {
        const json* acc = element(root, "accessors", a);
        if (!acc) continue;
        const std::string p = "/accessors/" + std::to_string(a);
        const long ct = get_or(*acc, "componentType", 0L);
        const std::uint32_t comp = component_bytes(ct);
        const std::string type =
            acc->contains("type") && (*acc)["type"].is_string() ? (*acc)["type"].get<std::string>() : "";
        const bool normalized = get_or(*acc, "normalized", false);
        if (normalized && (ct == 5126 || ct == 5125)) {
            ctx.issues.add("ACCESSOR_NORMALIZED_INVALID", child(p, "normalized"),
                           "Only (u)byte and (u)short accessors can be normalized.");
        }
        const std::uint64_t count = get_u(*acc, "count");
        if (const auto s = acc->find("sparse"); s != acc->end() && s->is_object()) {
            const std::string sp = child(p, "sparse");
            if (get_u(*s, "count") > count && acc->contains("count")) {
                ctx.issues.add("ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", child(sp, "count"),
                               "Sparse accessor overrides more elements (" + std::to_string(get_u(*s, "count")) +
                                   ") than the base accessor contains (" + std::to_string(count) + ").");
            }
            for (const char* part : {"indices", "values"}) {
                const auto it = s->find(part);
                if (it == s->end() || !it->is_object() || !it->contains("bufferView")) continue;
                const auto vi = as_index((*it)["bufferView"]);
                const json* view = vi ? element(root, "bufferViews", *vi) : nullptr;
                if (view && view->contains("byteStride")) {
                    ctx.issues.add("BUFFER_VIEW_INVALID_BYTE_STRIDE", child(child(sp, part), "bufferView"),
                                   "Only buffer views with raw vertex data can have byteStride.");
                }
            }
        }
        if (!acc->contains("bufferView") || comp == 0 || type_components(type) == 0) continue;
        const auto vi = as_index((*acc)["bufferView"]);
        const json* view = vi ? element(root, "bufferViews", *vi) : nullptr;
        if (!view) continue;
        const std::uint64_t offset = get_u(*acc, "byteOffset");
        const ElementLayout layout = element_layout(type, comp);
        if (layout.rows != 0 && offset % 4 != 0) {
            ctx.issues.add("ACCESSOR_MATRIX_ALIGNMENT", child(p, "byteOffset"),
                           "Matrix accessors must be aligned to 4-byte boundaries.");
        } else if (offset % comp != 0) {
            ctx.issues.add("ACCESSOR_OFFSET_ALIGNMENT", child(p, "byteOffset"),
                           "Offset " + std::to_string(offset) + " is not a multiple of componentType length " +
                               std::to_string(comp) + ".");
        }
        const std::uint64_t total = get_u(*view, "byteOffset") + offset;
        if (total % comp != 0) {
            ctx.issues.add("ACCESSOR_TOTAL_OFFSET_ALIGNMENT", p,
                           "Accessor's total byteOffset " + std::to_string(total) +
                               " isn't a multiple of componentType length " + std::to_string(comp) + ".");
        }
        const std::uint64_t view_stride = get_u(*view, "byteStride");
        if (view_stride != 0 && view_stride < layout.bytes) {
            ctx.issues.add("ACCESSOR_SMALL_BYTESTRIDE", p,
                           "Referenced bufferView's byteStride value " + std::to_string(view_stride) +
                               " is less than accessor element's length " + std::to_string(layout.bytes) + ".");
            continue;
        }
        const std::uint64_t stride = view_stride != 0 ? view_stride : layout.bytes;
        const std::uint64_t view_length = get_u(*view, "byteLength");
        // Saturating: a hostile count must not wrap around into a length that fits.
        const std::uint64_t length = count == 0                               ? 0
                                     : count - 1 > (UINT64_MAX >> 1) / stride ? UINT64_MAX >> 1
                                                                              : stride * (count - 1) + layout.last;
        if (view->contains("byteLength") && (offset > view_length || length > view_length - offset)) {
            ctx.issues.add("ACCESSOR_TOO_LONG", offset > view_length ? child(p, "byteOffset") : p,
                           "Accessor (offset: " + std::to_string(offset) + ", length: " + std::to_string(length) +
                               ") does not fit referenced bufferView [" + std::to_string(*vi) + "] length " +
                               std::to_string(view_length) + ".");
        }
    }
    // Per use: which views hold indices and which vertex data, strides where they are banned.
    enum class Use { None, Vertex, Index };
    std::map<std::size_t, Use> use;
    std::map<std::size_t, std::size_t> vertex_users;  // view -> accessors used as attributes
    for (std::size_t v = 0; v < nviews; ++v) {
        const json* view = element(root, "bufferViews", v);
        const std::uint64_t target = view ? get_u(*view, "target") : 0;
        if (target == 34962) use[v] = Use::Vertex;
        if (target == 34963) use[v] = Use::Index;
    }
    auto view_of = [&](const json& accessor_ref) -> std::pair<const json*, std::optional<std::size_t>> {
        const auto ai = as_index(accessor_ref);
        const json* acc = ai ? element(root, "accessors", *ai) : nullptr;
        if (!acc || !acc->contains("bufferView")) return {acc, std::nullopt};
        const auto vi = as_index((*acc)["bufferView"]);
        if (!vi || !element(root, "bufferViews", *vi)) return {acc, std::nullopt};
        return {acc, vi};
    };
    auto mark = [&](std::size_t v, Use u, const std::string& p) {
        auto& cur = use[v];
        if (cur != Use::None && cur != u) {
            ctx.issues.add("BUFFER_VIEW_TARGET_OVERRIDE", p,
                           std::string("Override of previously set bufferView target or usage. Initial: '") +
                               (cur == Use::Vertex ? "VertexBuffer" : "IndexBuffer") + "', new: '" +
                               (u == Use::Vertex ? "VertexBuffer" : "IndexBuffer") + "'.");
        }
        cur = u;
    };
    for_each_primitive(root, [&](const json& prim, const std::string& pp) {
        auto vertex = [&](const json& attrs, const std::string& ap) {
            if (!attrs.is_object()) return;
            for (const auto& it : attributes_in_order(attrs)) {
                const auto [acc, vi] = view_of(it.value());
                if (!vi) continue;
                const std::string p = child(ap, it.key());
                const json& view = root["bufferViews"][*vi];
                const std::uint64_t total = get_u(view, "byteOffset") + get_u(*acc, "byteOffset");
                if (total % 4 != 0 || get_u(view, "byteStride") % 4 != 0) {
                    ctx.issues.add("MESH_PRIMITIVE_ACCESSOR_UNALIGNED", p,
                                   "Vertex attribute data must be aligned to 4-byte boundaries.");
                }
                mark(*vi, Use::Vertex, p);
                const auto ai = *as_index(it.value());
                auto& first = vertex_users[*vi];
                if (first == 0) {
                    first = ai + 1;
                } else if (first != ai + 1 && !view.contains("byteStride")) {
                    ctx.issues.add("MESH_PRIMITIVE_ACCESSOR_WITHOUT_BYTESTRIDE", p,
                                   "bufferView.byteStride must be defined when two or more accessors use the same "
                                   "buffer view.");
                }
            }
        };
        // glTF-Validator's order: attributes, indices, targets (the first use sets a view's target).
        if (prim.contains("attributes")) vertex(prim["attributes"], child(pp, "attributes"));
        if (prim.contains("indices")) {
            const auto [acc, vi] = view_of(prim["indices"]);
            if (vi) {
                const json& view = root["bufferViews"][*vi];
                if (view.contains("byteStride")) {
                    ctx.issues.add("MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE", child(pp, "indices"),
                                   "bufferView.byteStride must not be defined for indices accessor.");
                }
                mark(*vi, Use::Index, child(pp, "indices"));
            }
        }
        if (prim.contains("targets") && prim["targets"].is_array()) {
            for (std::size_t t = 0; t < prim["targets"].size(); ++t)
                vertex(prim["targets"][t], child(child(pp, "targets"), t));
        }
    });
    for_each_object(root, "skins", [&](const json& skin, const std::string& sp, std::size_t) {
        if (!skin.contains("inverseBindMatrices")) return;
        const auto [acc, vi] = view_of(skin["inverseBindMatrices"]);
        if (vi && root["bufferViews"][*vi].contains("byteStride")) {
            ctx.issues.add("SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE", child(sp, "inverseBindMatrices"),
                           "bufferView.byteStride must not be defined for buffer views used by inverse bind matrices "
                           "accessors.");
        }
    });
    for_each_sampler(root, [&](const json& sampler, const std::string& sp) {
        for (const char* io : {"input", "output"}) {
            if (!sampler.contains(io)) continue;
            const auto [acc, vi] = view_of(sampler[io]);
            const std::string p = child(sp, io);
            if (vi && root["bufferViews"][*vi].contains("byteStride")) {
                ctx.issues.add("ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", p,
                               "bufferView.byteStride must not be defined for buffer views used by animation "
                               "sampler accessors.");
            }
            if (acc && std::string_view(io) == "input" && (!acc->contains("min") || !acc->contains("max"))) {
                ctx.issues.add("ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", p,
                               "accessor.min and accessor.max must be defined for animation input accessor.");
            }
        }
    });
}

std::vector<AccessorView> accessor_views(const Context& ctx, std::vector<std::size_t>* decoded) {
    std::vector<AccessorView> out;
    const json& root = ctx.root;
    // Accessors a Draco primitive decodes.
    std::vector<bool> draco(collection_size(root, "accessors"), false);
    for_each_primitive(root, [&](const json& prim, const std::string&) {
        const json* ext = object_at(prim, "extensions");
        if (!ext || !ext->contains("KHR_draco_mesh_compression")) return;
        auto flag = [&](const json& v) {
            if (const auto i = as_index(v); i && *i < draco.size()) draco[*i] = true;
        };
        if (prim.contains("indices")) flag(prim["indices"]);
        if (const json* attrs = object_at(prim, "attributes")) {
            for (const auto& a : *attrs) flag(a);
        }
    });
    for (std::size_t a = 0; a < draco.size(); ++a) {
        const json* acc = element(root, "accessors", a);
        if (!acc) continue;
        AccessorView v;
        v.index = a;
        v.pointer = "/accessors/" + std::to_string(a);
        v.component_type = static_cast<int>(get_or(*acc, "componentType", 0L));
        const std::uint32_t comp = component_bytes(v.component_type);
        const std::string type =
            acc->contains("type") && (*acc)["type"].is_string() ? (*acc)["type"].get<std::string>() : "";
        v.components = type_components(type);
        v.normalized = get_or(*acc, "normalized", false) && v.component_type != 5126;
        if (!acc->contains("count") || !as_index((*acc)["count"])) continue;
        v.count = *as_index((*acc)["count"]);
        if (comp == 0 || v.components == 0 || acc->contains("sparse")) continue;  // sparse: not checked here
        for (const char* bound : {"min", "max"}) {
            const auto it = acc->find(bound);
            if (it == acc->end() || !it->is_array() || it->size() != v.components) continue;
            std::vector<double> values;
            for (const auto& x : *it) {
                if (x.is_number()) values.push_back(x.get<double>());
            }
            if (values.size() != v.components) continue;
            (std::string_view(bound) == "min" ? v.min : v.max) = std::move(values);
        }
        const ElementLayout layout = element_layout(type, comp);
        v.column_stride = layout.column_stride;
        v.rows = layout.rows;
        if (!acc->contains("bufferView")) {
            if (draco[a]) {
                if (decoded) decoded->push_back(a);
                continue;
            }
            out.push_back(std::move(v));  // all zeros
            continue;
        }
        const auto vi = as_index((*acc)["bufferView"]);
        const json* view = vi ? element(root, "bufferViews", *vi) : nullptr;
        if (!view) continue;
        if (draco[a] || (*vi < ctx.compressed_view.size() && ctx.compressed_view[*vi])) {
            if (decoded) decoded->push_back(a);
            continue;
        }
        const auto b = view->contains("buffer") ? as_index((*view)["buffer"]) : std::nullopt;
        if (!b || *b >= ctx.buffers.size() || !ctx.buffers[*b]) continue;
        const auto& data = *ctx.buffers[*b];
        const std::uint64_t view_offset = get_u(*view, "byteOffset"), view_length = get_u(*view, "byteLength");
        const std::uint64_t offset = get_u(*acc, "byteOffset");
        const std::uint64_t stride = get_u(*view, "byteStride") != 0 ? get_u(*view, "byteStride") : layout.bytes;
        // Every element takes at least one byte of the view: a larger count cannot fit, and
        // stride * count below cannot overflow.
        if (stride < layout.bytes || v.count == 0 || v.count > view_length || offset > view_length) continue;
        const std::uint64_t need = offset + stride * (v.count - 1) + layout.last;
        if (view_offset > data.size() || view_length > data.size() - view_offset || need > view_length) continue;
        v.data = data.data() + view_offset + offset;
        v.stride = stride;
        out.push_back(std::move(v));
    }
    return out;
}

std::vector<AccessorUse> accessor_uses(const json& root) {
    std::vector<AccessorUse> uses;
    if (!root.is_object()) return uses;
    auto count_of = [&](const json& ref) -> std::uint64_t {
        const auto i = as_index(ref);
        const json* a = i ? element(root, "accessors", *i) : nullptr;
        return a ? get_u(*a, "count") : 0;
    };
    auto add = [&](AccessorUse::Kind kind, const json& ref, std::string pointer, std::uint64_t vertices = 0) {
        const auto i = as_index(ref);
        if (!i || !element(root, "accessors", *i)) return;
        uses.push_back(AccessorUse{kind, *i, std::move(pointer), vertices, false});
    };
    for_each_primitive(root, [&](const json& prim, const std::string& pp) {
        if (!prim.contains("attributes") || !prim["attributes"].is_object()) return;
        const json& attrs = prim["attributes"];
        std::uint64_t vertices = 0;
        if (attrs.contains("POSITION"))
            vertices = count_of(attrs["POSITION"]);
        else if (!attrs.empty())
            vertices = count_of(attrs.begin().value());
        if (prim.contains("indices")) add(AccessorUse::Kind::Indices, prim["indices"], child(pp, "indices"), vertices);
        for (auto it = attrs.begin(); it != attrs.end(); ++it) {
            const std::string p = child(child(pp, "attributes"), it.key());
            const std::string& name = it.key();
            if (name == "NORMAL")
                add(AccessorUse::Kind::Normal, it.value(), p);
            else if (name == "TANGENT")
                add(AccessorUse::Kind::Tangent, it.value(), p);
            else if (name.rfind("COLOR_", 0) == 0)
                add(AccessorUse::Kind::Color, it.value(), p);
            else if (name.rfind("WEIGHTS_", 0) == 0)
                add(AccessorUse::Kind::Weights, it.value(), p);
        }
    });
    for_each_object(root, "skins", [&](const json& skin, const std::string& sp, std::size_t) {
        if (skin.contains("inverseBindMatrices"))
            add(AccessorUse::Kind::InverseBindMatrices, skin["inverseBindMatrices"], child(sp, "inverseBindMatrices"));
    });
    const auto nodes = root.find("nodes");
    for (std::size_t n = 0; nodes != root.end() && nodes->is_array() && n < nodes->size(); ++n) {
        const json& node = (*nodes)[n];
        if (!node.is_object()) continue;
        const auto e = node.find("extensions");
        if (e == node.end() || !e->is_object() || !e->contains("EXT_mesh_gpu_instancing")) continue;
        const json& inst = (*e)["EXT_mesh_gpu_instancing"];
        if (!inst.is_object() || !inst.contains("attributes") || !inst["attributes"].is_object()) continue;
        if (inst["attributes"].contains("ROTATION")) {
            add(AccessorUse::Kind::InstanceRotation, inst["attributes"]["ROTATION"],
                "/nodes/" + std::to_string(n) + "/extensions/EXT_mesh_gpu_instancing/attributes/ROTATION");
        }
    }
    for_each_sampler(root, [&](const json& sampler, const std::string& sp) {
        if (sampler.contains("input")) add(AccessorUse::Kind::AnimationInput, sampler["input"], child(sp, "input"));
    });
    for_each_object(root, "animations", [&](const json& anim, const std::string& ap, std::size_t) {
        const json* samplers = array_at(anim, "samplers");
        const json* channels = array_at(anim, "channels");
        for (std::size_t c = 0; samplers && channels && c < channels->size(); ++c) {
            const json& ch = (*channels)[c];
            const json* target = ch.is_object() ? object_at(ch, "target") : nullptr;
            if (!target || get_or(*target, "path", std::string()) != "rotation" || !ch.contains("sampler")) continue;
            const auto si = as_index(ch["sampler"]);
            if (!si || *si >= samplers->size() || !(*samplers)[*si].is_object() || !(*samplers)[*si].contains("output"))
                continue;
            const json& sampler = (*samplers)[*si];
            add(AccessorUse::Kind::AnimationRotation, sampler["output"],
                child(child(child(ap, "channels"), c), "sampler"));
            if (!uses.empty() && uses.back().kind == AccessorUse::Kind::AnimationRotation)
                uses.back().cubic = get_or(sampler, "interpolation", std::string()) == "CUBICSPLINE";
        }
    });
    return uses;
}

}  // namespace verve::gl_asset_gen::validation
