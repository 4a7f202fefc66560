// gl_asset_gen's optional modules (the OpenImageIO image decoder, the Draco decoder): their
// build-tree paths. The search itself is common/'s verve::load_module (verve/module_loader.h).
#pragma once

#include "verve/module_loader.h"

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

}  // namespace verve::gl_asset_gen
