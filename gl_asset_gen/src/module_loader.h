// dlopen of gl_asset_gen's optional modules (the OpenImageIO image decoder, the Draco decoder):
// libraries whose load cost (relocations, resident pages) only the inputs that need them pay.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

namespace verve::gl_asset_gen {

// The modules' build-tree paths (compile definitions of the library, set in its CMakeLists.txt).
#ifdef VERVE_GL_ASSET_GEN_IMAGE_MODULE_PATH
inline constexpr const char* kImageModuleBuildPath = VERVE_GL_ASSET_GEN_IMAGE_MODULE_PATH;
#else
inline constexpr const char* kImageModuleBuildPath = nullptr;
#endif
#ifdef VERVE_GL_ASSET_GEN_DRACO_MODULE_PATH
inline constexpr const char* kDracoModuleBuildPath = VERVE_GL_ASSET_GEN_DRACO_MODULE_PATH;
#else
inline constexpr const char* kDracoModuleBuildPath = nullptr;
#endif

// A module's symbols, looked up once it is open.
struct LoadedModule {
    std::vector<void*> symbols;  // in the order asked for; empty when `error` is set
    std::string error;           // "cannot load the <what> (<file>): <every path tried and why>"
};

// The module `file_name`, searched at $`env_var`, beside the executable, in ../lib/verve-assets/
// from it, then at `build_path` (the build tree's copy; may be null): the first that opens and
// has every one of `symbols` (a module that lacks one is passed over).
LoadedModule load_module(const char* env_var, const char* file_name, const char* build_path,
                         std::initializer_list<const char*> symbols, const char* what);

}  // namespace verve::gl_asset_gen
