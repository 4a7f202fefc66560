// Animations (glTF 2.0 section 3.11): each channel against the node it targets and the sampler it
// reads, each sampler's accessors against its interpolation. The per-element checks of input and
// output data (increasing times, unit quaternions) are validate_accessor_data.cpp's. Codes,
// severities and pointers as glTF-Validator reports them in its fixtures
// (corpus/validator/test/base/data/animation/, skin/ignored_animated_transform.gltf).
#include <algorithm>
#include <map>

#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

// The output formats glTF 2.0 section 3.11 (table "Animation sampler output") allows per path.
std::vector<std::string> output_formats(const std::string& path) {
    if (path == "translation" || path == "scale") return {"{VEC3, FLOAT}"};
    const std::string type = path == "rotation" ? "VEC4" : path == "weights" ? "SCALAR" : "";
    if (type.empty()) return {};
    std::vector<std::string> out{"{" + type + ", FLOAT}"};
    for (const char* ct : {"BYTE", "UNSIGNED_BYTE", "SHORT", "UNSIGNED_SHORT"})
        out.push_back("{" + type + ", normalized " + ct + "}");
    return out;
}

std::string quoted_list(const std::vector<std::string>& items) {
    std::string s;
    for (const auto& i : items) s += (s.empty() ? "'" : ", '") + i + "'";
    return "(" + s + ")";
}

// The morph target count of a mesh (its first primitive's, as NODE_WEIGHTS_INVALID counts them);
// nullopt when the mesh has no morph targets.
std::optional<std::size_t> target_count(const json& mesh) {
    const json* prims = array_at(mesh, "primitives");
    if (!prims || prims->empty() || !(*prims)[0].is_object()) return std::nullopt;
    const json* t = array_at((*prims)[0], "targets");
    if (!t) return std::nullopt;
    return t->size();
}

}  // namespace

void check_animations(Context& ctx) {
    const json& root = ctx.root;
    for_each_object(root, "animations", [&](const json& anim, const std::string& p, std::size_t) {
        const json* samplers = array_at(anim, "samplers");
        const json* channels = array_at(anim, "channels");
        if (!samplers || !channels) return;  // UNDEFINED_PROPERTY (schema)
        for (std::size_t s = 0; s < samplers->size(); ++s) {
            const json& sampler = (*samplers)[s];
            if (!sampler.is_object() || !sampler.contains("input")) continue;
            const json* input = accessor_at(root, sampler["input"]);
            if (!input) continue;
            const std::string ip = child(child(child(p, "samplers"), s), "input");
            if (accessor_format(*input) != "{SCALAR, FLOAT}") {
                ctx.issues.add("ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", ip,
                               "Invalid Animation sampler input accessor format '" + accessor_format(*input) +
                                   "'. Must be one of ('{SCALAR, FLOAT}').");
            }
            const auto count = get_or(*input, "count", std::uint64_t{0});
            if (get_or(sampler, "interpolation", std::string()) == "CUBICSPLINE" && input->contains("count") &&
                count < 2) {
                ctx.issues.add(
                    "ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", ip,
                    "Animation sampler output accessor with 'CUBICSPLINE' interpolation must have at least 2 "
                    "elements. Got " +
                        std::to_string(count) + ".");
            }
        }
        // (node, path) of each channel, for duplicate targets.
        std::vector<std::pair<std::size_t, std::string>> targets(channels->size(), {SIZE_MAX, ""});
        for (std::size_t c = 0; c < channels->size(); ++c) {
            const json& ch = (*channels)[c];
            if (!ch.is_object()) continue;
            const std::string cp = child(child(p, "channels"), c);
            const json* target = object_at(ch, "target");
            if (!target) continue;
            const std::string path = get_or(*target, "path", std::string());
            const auto ni = target->contains("node") ? as_index((*target)["node"]) : std::nullopt;
            const json* node = ni ? element(root, "nodes", *ni) : nullptr;
            if (node) targets[c] = {*ni, path};
            const json* mesh = nullptr;
            if (node && node->contains("mesh")) {
                if (const auto mi = as_index((*node)["mesh"])) mesh = element(root, "meshes", *mi);
            }
            const std::string tp = child(cp, "target");
            if (node && (path == "translation" || path == "rotation" || path == "scale")) {
                if (node->contains("matrix")) {
                    ctx.issues.add("ANIMATION_CHANNEL_TARGET_NODE_MATRIX", tp,
                                   "Animation channel cannot target TRS properties of a node with defined matrix.");
                }
                if (node->contains("skin")) {
                    ctx.issues.add("ANIMATION_CHANNEL_TARGET_NODE_SKIN", child(tp, "path"),
                                   "Animated TRS properties will not affect a skinned mesh.");
                }
            } else if (node && path == "weights" && !(mesh && target_count(*mesh))) {
                ctx.issues.add("ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS", tp,
                               "Animation channel cannot target WEIGHTS when mesh does not have morph targets.");
            }
            // The sampler's output against the path: its format, and its count against the input's.
            const auto si = ch.contains("sampler") ? as_index(ch["sampler"]) : std::nullopt;
            if (!si || *si >= samplers->size() || !(*samplers)[*si].is_object()) continue;
            const json& sampler = (*samplers)[*si];
            const json* output = sampler.contains("output") ? accessor_at(root, sampler["output"]) : nullptr;
            if (!output) continue;
            const std::string sp = child(cp, "sampler");
            const auto formats = output_formats(path);
            const std::string format = accessor_format(*output);
            if (!formats.empty() && std::find(formats.begin(), formats.end(), format) == formats.end()) {
                ctx.issues.add("ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", sp,
                               "Invalid animation sampler output accessor format '" + format + "' for path '" + path +
                                   "'. Must be one of " + quoted_list(formats) + ".");
            }
            const json* input = sampler.contains("input") ? accessor_at(root, sampler["input"]) : nullptr;
            if (!input || !input->contains("count") || !output->contains("count") || formats.empty()) continue;
            std::uint64_t expected = get_or(*input, "count", std::uint64_t{0});
            if (get_or(sampler, "interpolation", std::string("LINEAR")) == "CUBICSPLINE") expected *= 3;
            if (path == "weights") expected *= mesh ? target_count(*mesh).value_or(0) : 0;
            const auto found = get_or(*output, "count", std::uint64_t{0});
            if (expected != 0 && expected != found) {
                ctx.issues.add("ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", sp,
                               "Animation sampler output accessor of count " + std::to_string(expected) +
                                   " expected. Found " + std::to_string(found) + ".");
            }
        }
        // Two channels of one animation that drive the same property of the same node. Each channel
        // names the next one with its target (glTF-Validator names every later one: the same pairs
        // when there are two, and linear time whatever a hostile file holds).
        std::map<std::pair<std::size_t, std::string>, std::size_t> next;
        for (std::size_t c = targets.size(); c-- > 0;) {
            if (targets[c].first == SIZE_MAX) continue;
            const auto [it, fresh] = next.try_emplace(targets[c], c);
            if (!fresh) {
                ctx.issues.add("ANIMATION_DUPLICATE_TARGETS", child(child(child(p, "channels"), c), "target"),
                               "Animation channel has the same target as channel " + std::to_string(it->second) + ".");
                it->second = c;
            }
        }
    });
}

}  // namespace verve::gl_asset_gen::validation
