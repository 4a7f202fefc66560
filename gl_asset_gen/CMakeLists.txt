# gl_asset_gen: glTF 2.0 -> .vmesh. The library holds the logic (a folder per stage: src/<stage>/,
# include/verve/gl_asset_gen/<stage>/; docs/gl_asset_gen-internals.md, "Layout"); the tool is a thin main
# over verve::gl_asset_gen::run.
verve_require_config(TinyGLTF libtinygltf-dev)
verve_require_config(meshoptimizer libmeshoptimizer-dev)
verve_require_config(TBB libtbb-dev)
# zlib: the PNG writer of converted spec-gloss textures (src/textures/png_encode.cpp).
verve_require_pkgconfig(ZLIB zlib zlib1g-dev)
# Debian's libdraco.so also exports a tinygltf (another version and struct layout): only the Draco
# module below links it; TinyGLTF stays a PUBLIC dependency, so a test binary that links draco too
# (tests/gl_asset_gen) names libtinygltf first and its symbols win.
verve_require_config(draco libdraco-dev)
# OpenImageIO through pkg-config: Debian 12's CMake config names /usr/include/opencv4 and the
# iconvert tool, which exist only with libopencv-dev and openimageio-tools.
verve_require_pkgconfig(OpenImageIO OpenImageIO libopenimageio-dev)
# libjpeg-turbo: 8-bit JPEG textures decoded directly (src/textures/image_decode_direct.h says why).
verve_require_pkgconfig(jpeg libjpeg libjpeg62-turbo-dev)

verve_add_library(verve_gl_asset_gen gl_asset_gen
  SOURCES
    src/load/load.cpp
    src/load/decompress.cpp
    src/load/decompress_meshopt.cpp
    src/geometry/geometry_encode.cpp
    src/load/decompress_draco.cpp
    src/validate/validate.cpp
    src/validate/validate_issues.cpp
    src/validate/validate_glb.cpp
    src/validate/validate_schema.cpp
    src/validate/validate_extensions.cpp
    src/validate/validate_references.cpp
    src/validate/validate_uris.cpp
    src/validate/validate_accessors.cpp
    src/validate/validate_accessor_data.cpp
    src/validate/validate_skins.cpp
    src/validate/validate_skin_data.cpp
    src/validate/validate_animations.cpp
    src/validate/validate_unused.cpp
    src/validate/validate_images.cpp
    src/validate/validate_asset.cpp
    src/validate/validate_extension_rules.cpp
    src/validate/validate_tolerance.cpp
    src/accessors.cpp
    src/geometry.cpp
    src/geometry/primitives.cpp
    src/scene/bake_transforms.cpp
    src/geometry/tangents.cpp
    src/textures/materials.cpp
    src/textures/spec_gloss.cpp
    src/textures/png_encode.cpp
    src/textures/textures.cpp
    src/textures/texture_encode.cpp
    src/textures/image_decode_direct.cpp
    src/geometry/variants.cpp
    src/geometry/optimize.cpp
    src/scene/morph.cpp
    src/scene/instancing.cpp
    src/geometry/triangle_order.cpp
    src/scene/skin.cpp
    src/output/compile.cpp
    src/output/provenance.cpp
    src/geometry/submesh_merge.cpp
    src/output/report.cpp
    src/output/validation_report.cpp
    src/load/sandbox.cpp
    src/load/memory_estimate.cpp
    src/output/depfile.cpp
    src/batch/batch.cpp
    src/batch/batch_shards.cpp
  PUBLIC_LIBS verve::formats TinyGLTF::TinyGLTF
  PRIVATE_LIBS meshoptimizer::meshoptimizer TBB::tbb PkgConfig::ZLIB nlohmann_json::nlohmann_json PkgConfig::jpeg ${CMAKE_DL_LIBS})
# Private headers (src/<stage>/*.h) are included from their own folder; src/ is on the path for
# the few shared by every stage (module_loader.h).
target_include_directories(verve_gl_asset_gen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Images are decoded with OpenImageIO, never with tinygltf's bundled stb_image.
target_compile_definitions(verve_gl_asset_gen PUBLIC
  TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)

# gl_asset_gen's dlopened modules (src/module_loader.h: their paths; the search is common/'s): built beside the tool, installed in
# lib/verve-assets/, and found at their build-tree path by the library's tests.
function(verve_gl_asset_gen_module name source lib define)
  add_library(${name} MODULE ${source})
  target_link_libraries(${name} PRIVATE ${lib})
  set_target_properties(${name} PROPERTIES PREFIX "lib" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin" CXX_VISIBILITY_PRESET hidden)
  verve_target_defaults(${name})
  install(TARGETS ${name} LIBRARY DESTINATION lib/verve-assets)
  add_dependencies(verve_gl_asset_gen ${name})
  target_compile_definitions(verve_gl_asset_gen PRIVATE ${define}="$<TARGET_FILE:${name}>")
endfunction()
# OpenImageIO lives in a module loaded on the first image decode (src/textures/image_module.h says why).
verve_gl_asset_gen_module(verve_gl_asset_gen_oiio src/textures/image_module_oiio.cpp PkgConfig::OpenImageIO
  VERVE_GL_ASSET_GEN_IMAGE_MODULE_PATH)
# libdraco lives in a module loaded on the first KHR_draco_mesh_compression primitive
# (src/load/draco_module.h says why); nothing else links it, so its own tinygltf copy is never the one
# the tool's glTF code binds to.
verve_gl_asset_gen_module(verve_gl_asset_gen_draco src/load/draco_module.cpp draco::draco
  VERVE_GL_ASSET_GEN_DRACO_MODULE_PATH)

# The tool: main.cpp dispatches to the subcommands in cli/ (one file each) or compiles one asset.
verve_add_tool(gl_asset_gen
  SOURCES main.cpp cli/validate_command.cpp cli/batch_command.cpp cli/batch_merge_command.cpp
    cli/compile_flags.cpp cli/limits_flags.cpp
  LIBS verve::gl_asset_gen CLI11::CLI11)
# The C and C++ runtimes first in the tool's DT_NEEDED list: the dynamic loader looks every symbol
# up in that order, and most of the ~3,000 it binds at start-up (libstdc++'s own, libc's) then
# stop at the second or third library instead of passing the ten others first. A 200-triangle
# grid: 6.61M -> 5.64M instructions (docs/benchmarks.md). Link order only: of the other libraries
# only tinygltf defines symbols the runtimes define too, two inline instantiations of libstdc++
# templates (the same code), which now bind to libstdc++'s copy.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(gl_asset_gen PRIVATE "LINKER:--push-state,--no-as-needed" "-lstdc++" "-l:libm.so.6"
    "-l:libc.so.6" "LINKER:--pop-state")
endif()
