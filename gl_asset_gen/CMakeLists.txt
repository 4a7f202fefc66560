# gl_asset_gen: glTF 2.0 -> .vmesh. The library holds the logic (one file per stage); the tool is
# a thin main over verve::gl_asset_gen::run.
verve_require_config(TinyGLTF libtinygltf-dev)
verve_require_config(meshoptimizer libmeshoptimizer-dev)
verve_require_config(TBB libtbb-dev)
# OpenImageIO through pkg-config: Debian 12's CMake config names /usr/include/opencv4 and the
# iconvert tool, which exist only with libopencv-dev and openimageio-tools.
verve_require_pkgconfig(OpenImageIO OpenImageIO libopenimageio-dev)

verve_add_library(verve_gl_asset_gen gl_asset_gen
  SOURCES
    src/load.cpp
    src/validate.cpp
    src/accessors.cpp
    src/geometry.cpp
    src/primitives.cpp
    src/bake_transforms.cpp
    src/tangents.cpp
    src/materials.cpp
    src/textures.cpp
    src/variants.cpp
    src/optimize.cpp
    src/compile.cpp
    src/report.cpp
  PUBLIC_LIBS verve::formats TinyGLTF::TinyGLTF
  PRIVATE_LIBS meshoptimizer::meshoptimizer PkgConfig::OpenImageIO TBB::tbb nlohmann_json::nlohmann_json)
# Images are decoded with OpenImageIO, never with tinygltf's bundled stb_image.
target_compile_definitions(verve_gl_asset_gen PUBLIC
  TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)

verve_add_tool(gl_asset_gen SOURCES main.cpp LIBS verve::gl_asset_gen CLI11::CLI11)
