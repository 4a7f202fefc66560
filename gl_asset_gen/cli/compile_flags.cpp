#include "compile_flags.h"

namespace verve::gl_asset_gen::cli {

namespace {

// "raw", "png", "webp" or "webp:Q" with Q an integer 0..100; false for anything else.
bool parse_texture_encoding(const std::string& text, Options& options) {
    if (text == "raw" || text == "png" || text == "webp") {
        options.texture_codec = text == "raw"   ? TextureCodec::Raw
                                : text == "png" ? TextureCodec::Png
                                                : TextureCodec::Webp;
        return true;
    }
    if (text.rfind("webp:", 0) != 0 || text.size() < 6 || text.size() > 8) return false;
    int quality = 0;
    for (char c : text.substr(5)) {
        if (c < '0' || c > '9') return false;
        quality = quality * 10 + (c - '0');
    }
    if (quality > 100) return false;
    options.texture_codec = TextureCodec::Webp;
    options.texture_quality = quality;
    return true;
}

CLI::Validator texture_encoding_validator() {
    return CLI::Validator(
        [](std::string& text) {
            Options scratch;
            return parse_texture_encoding(text, scratch)
                       ? std::string()
                       : "'" + text + "' is not raw, png, webp or webp:QUALITY with QUALITY 0..100";
        },
        "raw|png|webp[:QUALITY]");
}

// "auto" (0) or an integer 8..16.
std::uint32_t parse_bits(const std::string& text) {
    if (text == "auto") return 0;
    if (text.empty() || text.size() > 2 || text.find_first_not_of("0123456789") != std::string::npos) return 1;
    const auto bits = static_cast<std::uint32_t>(std::stoul(text));
    return bits >= 8 && bits <= 16 ? bits : 1;
}

CLI::Validator bits_validator() {
    return CLI::Validator(
        [](std::string& text) {
            return parse_bits(text) != 1 ? std::string() : "'" + text + "' is neither auto nor an integer 8..16";
        },
        "auto|8..16");
}

void add_geometry_flags(CLI::App& app, CompileFlags& flags) {
    app.add_option("--geometry", flags.geometry,
                   "vertex and index streams: raw (float32), quantized (normalized integer attributes) or compressed "
                   "(default: quantized, then coded with meshoptimizer's vertex and index codecs)")
        ->check(CLI::IsMember({"raw", "quantized", "compressed"}));
    app.add_option("--position-bits", flags.position_bits,
                   "position bits per axis: auto (default: the fewest per submesh whose error stays within 1e-4 of "
                   "the scene diagonal) or 8..16")
        ->check(bits_validator());
    app.add_option("--normal-bits", flags.normal_bits, "octahedral normal bits per component: 8 (default) or 16")
        ->check(CLI::IsMember({8u, 16u}));
    app.add_option("--tangent-bits", flags.tangent_bits, "octahedral tangent bits per component: 8 (default) or 16")
        ->check(CLI::IsMember({8u, 16u}));
    app.add_option("--uv-bits", flags.uv_bits,
                   "uv bits per component: auto (default: the fewest whose error stays within a quarter texel of the "
                   "largest texture sampling the set; float32 where 16 bits cannot) or 8..16")
        ->check(bits_validator());
    app.add_option("--color-bits", flags.color_bits, "vertex colour bits per channel: 8 (default) or 16")
        ->check(CLI::IsMember({8u, 16u}));
}

void apply_geometry_flags(const CompileFlags& flags, Options& options) {
    GeometryOptions& g = options.geometry;
    g.level = flags.geometry == "raw"         ? GeometryLevel::Raw
              : flags.geometry == "quantized" ? GeometryLevel::Quantized
                                              : GeometryLevel::Compressed;
    g.quantize.position_bits = parse_bits(flags.position_bits);
    g.quantize.normal_bits = flags.normal_bits;
    g.quantize.tangent_bits = flags.tangent_bits;
    g.quantize.uv_bits = parse_bits(flags.uv_bits);
    g.quantize.color_bits = flags.color_bits;
}

void add_geometry_words(const CompileFlags& flags, std::vector<std::string>& words) {
    if (flags.geometry != "compressed") words.insert(words.end(), {"--geometry", flags.geometry});
    if (flags.position_bits != "auto") words.insert(words.end(), {"--position-bits", flags.position_bits});
    if (flags.normal_bits != 8) words.insert(words.end(), {"--normal-bits", std::to_string(flags.normal_bits)});
    if (flags.tangent_bits != 8) words.insert(words.end(), {"--tangent-bits", std::to_string(flags.tangent_bits)});
    if (flags.uv_bits != "auto") words.insert(words.end(), {"--uv-bits", flags.uv_bits});
    if (flags.color_bits != 8) words.insert(words.end(), {"--color-bits", std::to_string(flags.color_bits)});
}

}  // namespace

void add_compile_flags(CLI::App& app, CompileFlags& flags) {
    app.add_option("--max-texture-size", flags.max_texture_size,
                   "downscale textures whose larger edge exceeds N texels (1..16384; default: no limit)")
        ->check(CLI::Range(1u, 16384u));
    app.add_option("--texture-encoding", flags.texture_encoding,
                   "texture levels: raw (RGBA8, every level), png (lossless) or webp[:QUALITY] (default; lossy at "
                   "QUALITY 0..100, default 80; data maps at the lowest of Q-20, Q, lossless within their error "
                   "budget; level 0 "
                   "stored, the mips regenerated by the reader)")
        ->check(texture_encoding_validator());
    app.add_flag("--no-optimize", flags.no_optimize,
                 "skip meshoptimizer's vertex-cache, overdraw and vertex-fetch passes");
    app.add_flag("--flatten-instances", flags.flatten,
                 "bake one copy per use instead of GPU instances (a mesh used by several nodes, "
                 "each EXT_mesh_gpu_instancing instance)");
    app.add_flag("--keep-submeshes", flags.keep_submeshes,
                 "keep every primitive its own submesh instead of merging the primitives that draw with "
                 "the same material, textures and streams (as gltfpack -km)");
    app.add_flag("--keep-nodes", flags.keep_nodes,
                 "merge primitives only within a node: every node keeps its name and box (as gltfpack -kn); by "
                 "default small ones of the nodes not drawn instanced also merge across nodes");
    app.add_flag("--strict", flags.strict,
                 "make what vmesh cannot store an error instead of a warning: skinned meshes "
                 "(otherwise baked in the rest pose, SkinBaked) and animations (AnimationIgnored); and "
                 "refuse the glTF-Validator Errors compilation otherwise tolerates (they change nothing "
                 "it reads: an empty children array, declared bounds, ...)");
    app.add_option("--morph-precision", flags.morph_precision,
                   "morph atlas texels: f16 (RGBA16F, default) or f32 (RGBA32F)")
        ->check(CLI::IsMember({"f16", "f32"}));
    app.add_option("--morph-atlas-width", flags.morph_atlas_width,
                   "morph atlas row length in texels (1..16384; default 2048, the WebGL2 minimum)")
        ->check(CLI::Range(1u, 16384u));
    app.add_flag("--fsync", flags.fsync,
                 "flush every written file to disk before renaming it into place (outputs that must "
                 "survive a power loss; renaming alone is already atomic)");
    add_geometry_flags(app, flags);
}

void apply_compile_flags(const CompileFlags& flags, Options& options) {
    options.max_texture_size = flags.max_texture_size;
    parse_texture_encoding(flags.texture_encoding, options);
    options.optimize = !flags.no_optimize;
    options.flatten_instances = flags.flatten;
    options.keep_submeshes = flags.keep_submeshes;
    options.keep_nodes = flags.keep_nodes;
    options.strict = flags.strict;
    options.morph_precision = flags.morph_precision == "f32" ? MorphPrecision::F32 : MorphPrecision::F16;
    options.morph_atlas_width = flags.morph_atlas_width;
    options.fsync = flags.fsync;
    apply_geometry_flags(flags, options);
}

std::vector<std::string> compile_flag_words(const CompileFlags& flags) {
    std::vector<std::string> words;
    if (flags.max_texture_size != 0)
        words.insert(words.end(), {"--max-texture-size", std::to_string(flags.max_texture_size)});
    if (flags.texture_encoding != "webp") words.insert(words.end(), {"--texture-encoding", flags.texture_encoding});
    if (flags.no_optimize) words.push_back("--no-optimize");
    if (flags.flatten) words.push_back("--flatten-instances");
    if (flags.keep_submeshes) words.push_back("--keep-submeshes");
    if (flags.keep_nodes) words.push_back("--keep-nodes");
    if (flags.strict) words.push_back("--strict");
    if (flags.morph_precision != "f16") words.insert(words.end(), {"--morph-precision", flags.morph_precision});
    if (flags.morph_atlas_width != 2048)
        words.insert(words.end(), {"--morph-atlas-width", std::to_string(flags.morph_atlas_width)});
    if (flags.fsync) words.push_back("--fsync");
    add_geometry_words(flags, words);
    return words;
}

}  // namespace verve::gl_asset_gen::cli
