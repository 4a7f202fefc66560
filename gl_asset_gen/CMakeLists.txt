# gl_asset_gen: glTF 2.0 -> .vmesh. The library holds the logic (one file per stage); the tool is
# a thin main over verve::gl_asset_gen::run.
verve_require_config(TinyGLTF libtinygltf-dev)
verve_require_config(meshoptimizer libmeshoptimizer-dev)
verve_require_config(TBB libtbb-dev)
# zlib: the PNG writer of converted spec-gloss textures (src/png_encode.cpp).
verve_require_pkgconfig(ZLIB zlib zlib1g-dev)
# Debian's libdraco.so also exports a tinygltf (another version and struct layout): only the Draco
# module below links it; TinyGLTF stays a PUBLIC dependency, so a test binary that links draco too
# (tests/gl_asset_gen) names libtinygltf first and its symbols win.
verve_require_config(draco libdraco-dev)
# OpenImageIO through pkg-config: Debian 12's CMake config names /usr/include/opencv4 and the
# iconvert tool, which exist only with libopencv-dev and openimageio-tools.
verve_require_pkgconfig(OpenImageIO OpenImageIO libopenimageio-dev)
# libjpeg-turbo: 8-bit JPEG textures decoded directly (src/image_decode_direct.h says why).
verve_require_pkgconfig(jpeg libjpeg libjpeg62-turbo-dev)

verve_add_library(verve_gl_asset_gen gl_asset_gen
  SOURCES
    src/load.cpp
    src/decompress.cpp
    src/decompress_meshopt.cpp
    src/geometry_encode.cpp
    src/decompress_draco.cpp
    src/module_loader.cpp
    src/validate.cpp
    src/validate_issues.cpp
    src/validate_glb.cpp
    src/validate_schema.cpp
    src/validate_extensions.cpp
    src/validate_references.cpp
    src/validate_uris.cpp
    src/validate_accessors.cpp
    src/validate_accessor_data.cpp
    src/validate_skins.cpp
    src/validate_skin_data.cpp
    src/validate_animations.cpp
    src/validate_unused.cpp
    src/validate_images.cpp
    src/validate_asset.cpp
    src/validate_extension_rules.cpp
    src/validate_tolerance.cpp
    src/accessors.cpp
    src/geometry.cpp
    src/primitives.cpp
    src/bake_transforms.cpp
    src/tangents.cpp
    src/materials.cpp
    src/spec_gloss.cpp
    src/png_encode.cpp
    src/textures.cpp
    src/texture_encode.cpp
    src/image_decode_direct.cpp
    src/variants.cpp
    src/optimize.cpp
    src/morph.cpp
    src/instancing.cpp
    src/triangle_order.cpp
    src/skin.cpp
    src/compile.cpp
    src/submesh_merge.cpp
    src/report.cpp
    src/sandbox.cpp
    src/memory_estimate.cpp
    src/depfile.cpp
    src/batch.cpp
    src/batch_shards.cpp
  PUBLIC_LIBS verve::formats TinyGLTF::TinyGLTF
  PRIVATE_LIBS meshoptimizer::meshoptimizer TBB::tbb PkgConfig::ZLIB nlohmann_json::nlohmann_json PkgConfig::jpeg ${CMAKE_DL_LIBS})
# Images are decoded with OpenImageIO, never with tinygltf's bundled stb_image.
target_compile_definitions(verve_gl_asset_gen PUBLIC
  TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)

# gl_asset_gen's dlopened modules (src/module_loader.h): built beside the tool, installed in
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
# OpenImageIO lives in a module loaded on the first image decode (src/image_module.h says why).
verve_gl_asset_gen_module(verve_gl_asset_gen_oiio src/image_module_oiio.cpp PkgConfig::OpenImageIO
  VERVE_GL_ASSET_GEN_IMAGE_MODULE_PATH)
# libdraco lives in a module loaded on the first KHR_draco_mesh_compression primitive
# (src/draco_module.h says why); nothing else links it, so its own tinygltf copy is never the one
# the tool's glTF code binds to.
verve_gl_asset_gen_module(verve_gl_asset_gen_draco src/draco_module.cpp draco::draco
  VERVE_GL_ASSET_GEN_DRACO_MODULE_PATH)

# The tool: main.cpp dispatches to the subcommands in cli/ (one file each) or compiles one asset.
verve_add_tool(gl_asset_gen
  SOURCES main.cpp cli/validate_command.cpp cli/batch_command.cpp cli/batch_merge_command.cpp
    cli/compile_flags.cpp cli/limits_flags.cpp
  LIBS verve::gl_asset_gen CLI11::CLI11 TBB::tbb)
