#include "compile_flags.h"

namespace verve::gl_asset_gen::cli {

void add_compile_flags(CLI::App& app, CompileFlags& flags) {
    app.add_option("--max-texture-size", flags.max_texture_size,
                   "downscale textures whose larger edge exceeds N texels (1..16384; default: no limit)")
        ->check(CLI::Range(1u, 16384u));
    app.add_flag("--no-optimize", flags.no_optimize,
                 "skip meshoptimizer's vertex-cache, overdraw and vertex-fetch passes");
    app.add_flag("--flatten-instances", flags.flatten,
                 "bake one copy per use instead of GPU instances (a mesh used by several nodes, "
                 "each EXT_mesh_gpu_instancing instance)");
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
}

void apply_compile_flags(const CompileFlags& flags, Options& options) {
    options.max_texture_size = flags.max_texture_size;
    options.optimize = !flags.no_optimize;
    options.flatten_instances = flags.flatten;
    options.strict = flags.strict;
    options.morph_precision = flags.morph_precision == "f32" ? MorphPrecision::F32 : MorphPrecision::F16;
    options.morph_atlas_width = flags.morph_atlas_width;
    options.fsync = flags.fsync;
}

std::vector<std::string> compile_flag_words(const CompileFlags& flags) {
    std::vector<std::string> words;
    if (flags.max_texture_size != 0) words.insert(words.end(), {"--max-texture-size", std::to_string(flags.max_texture_size)});
    if (flags.no_optimize) words.push_back("--no-optimize");
    if (flags.flatten) words.push_back("--flatten-instances");
    if (flags.strict) words.push_back("--strict");
    if (flags.morph_precision != "f16") words.insert(words.end(), {"--morph-precision", flags.morph_precision});
    if (flags.morph_atlas_width != 2048)
        words.insert(words.end(), {"--morph-atlas-width", std::to_string(flags.morph_atlas_width)});
    if (flags.fsync) words.push_back("--fsync");
    return words;
}

}  // namespace verve::gl_asset_gen::cli
