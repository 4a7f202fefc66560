// The options hash of a .vmesh's provenance (provenance.h has the policy).
#include "verve/gl_asset_gen/output/provenance.h"

#include <bit>
#include <cstddef>

namespace verve::gl_asset_gen {
namespace {

// The number of fields of an aggregate: the most initializers `T{...}` accepts. A field added to
// Options (or to the structs inside it) changes a count below and so fails to compile until it is
// sorted: mixed into options_hash, or listed there as changing no output byte.
struct AnyField {
    template <class T>
    operator T() const;  // never defined: used in unevaluated braces only
};
template <class T, class... Fields>
constexpr std::size_t field_count() {
    if constexpr (requires { T{Fields{}..., AnyField{}}; })
        return field_count<T, Fields..., AnyField>();
    else
        return sizeof...(Fields);
}

static_assert(field_count<Options>() == 17,
              "sort the new Options field: into options_hash, or into its list of "
              "options that change no byte (provenance.h)");
static_assert(field_count<GeometryOptions>() == 2, "sort the new GeometryOptions field (provenance.h)");
static_assert(field_count<vmesh::QuantizeOptions>() == 7, "sort the new QuantizeOptions field (provenance.h)");

}  // namespace

std::uint64_t options_hash(const Options& o) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](std::uint64_t v) {
        for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * 1099511628211ull;
    };
    // Every option that can change a byte, whatever its value (a default is hashed like any other
    // value: a changed default changes the hash too).
    mix(o.max_texture_size);
    mix(static_cast<std::uint64_t>(o.texture_codec));
    mix(static_cast<std::uint64_t>(o.texture_quality));
    mix(o.optimize ? 1 : 0);
    mix(o.flatten_instances ? 1 : 0);
    mix(o.keep_submeshes ? 1 : 0);
    mix(o.keep_nodes ? 1 : 0);
    mix(o.morph_precision == MorphPrecision::F32 ? 1 : 0);
    mix(o.morph_atlas_width);
    mix(static_cast<std::uint64_t>(o.geometry.level));
    const vmesh::QuantizeOptions& q = o.geometry.quantize;
    for (std::uint32_t bits : {q.position_bits, q.normal_bits, q.tangent_bits, q.uv_bits, q.color_bits}) mix(bits);
    mix(std::bit_cast<std::uint64_t>(q.position_budget));
    mix(std::bit_cast<std::uint64_t>(q.uv_budget_texels));
    // Left out, as changing no output byte (output_revision_test.cpp checks it): measure_textures,
    // strict (it only turns warnings into errors), fsync, jobs, allowed_roots, max_memory,
    // max_data_uri.
    return h;
}

}  // namespace verve::gl_asset_gen
