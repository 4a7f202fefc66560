#include "compile_flags.h"

namespace verve::gl_asset_gen::cli {

void add_compile_flags(CLI::App& app, CompileFlags& flags) {
    app.add_option("--max-texture-size", flags.max_texture_size,
                   "downscale textures whose larger edge exceeds N texels (1..16384; default: no limit)")
        ->check(CLI::Range(1u, 16384u));
    app.add_flag("--no-optimize", flags.no_optimize,
                 "skip meshoptimizer's vertex-cache, overdraw and vertex-fetch passes");
    app.add_flag("--flatten-instances", flags.flatten,
                 "bake a mesh used by several nodes into one copy per node without a warning");
}

void apply_compile_flags(const CompileFlags& flags, Options& options) {
    options.max_texture_size = flags.max_texture_size;
    options.optimize = !flags.no_optimize;
    options.flatten_instances = flags.flatten;
}

std::vector<std::string> compile_flag_words(const CompileFlags& flags) {
    std::vector<std::string> words;
    if (flags.max_texture_size != 0) words.insert(words.end(), {"--max-texture-size", std::to_string(flags.max_texture_size)});
    if (flags.no_optimize) words.push_back("--no-optimize");
    if (flags.flatten) words.push_back("--flatten-instances");
    return words;
}

}  // namespace verve::gl_asset_gen::cli
