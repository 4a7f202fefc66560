# runtime/: loads .vmesh/.venv/ltc.bin, builds the draw-command stream and replays it on headless
# OpenGL ES 3.0 (Mesa EGL, surfaceless platform). Library verve::runtime, thin main vpreview.
# CMake 3.25's FindOpenGL has no GLES3 component: EGL and GLESv2 come through pkg-config.
verve_require_pkgconfig(EGL egl libegl-dev)
verve_require_pkgconfig(GLESv2 glesv2 libgles-dev)
# OpenImageIO through pkg-config: Debian 12's CMake config names /usr/include/opencv4.
verve_require_pkgconfig(OpenImageIO OpenImageIO libopenimageio-dev)

verve_add_library(verve_runtime runtime
  SOURCES
    src/camera.cpp
    src/cull.cpp
    src/lights.cpp
    src/fog.cpp
    src/shadow_plan.cpp
    src/scene.cpp
    src/dfg.cpp
    src/draw_stream.cpp
    src/morph.cpp
    src/shader_variant.cpp
    src/shaders_vertex.cpp
    src/shaders_pbr.cpp
    src/shaders_passes.cpp
    src/egl_context.cpp
    src/gl_program.cpp
    src/gl_scene.cpp
    src/shadow_atlases.cpp
    src/prepass.cpp
    src/renderer.cpp
    src/image.cpp
    src/preview.cpp
  PUBLIC_LIBS verve::formats
  PRIVATE_LIBS PkgConfig::EGL PkgConfig::GLESv2 PkgConfig::OpenImageIO)

verve_add_tool(vpreview SOURCES main.cpp webgl2_backend.cpp LIBS verve::runtime CLI11::CLI11 nlohmann_json::nlohmann_json)

# The shader texts and variant defines for the web library (web/src/shaders.js): one copy of each
# shader for both runtimes. <build>/web/shaders.json is what the browser fetches.
add_executable(vshader_export shader_export_main.cpp)
target_link_libraries(vshader_export PRIVATE verve::runtime nlohmann_json::nlohmann_json)
verve_target_defaults(vshader_export)
set_target_properties(vshader_export PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(VERVE_WEB_SHADERS ${PROJECT_BINARY_DIR}/web/shaders.json)
add_custom_command(OUTPUT ${VERVE_WEB_SHADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/web
  COMMAND vshader_export ${VERVE_WEB_SHADERS}
  DEPENDS vshader_export
  COMMENT "Exporting the runtime's GLSL for the web library")
add_custom_target(web_shaders ALL DEPENDS ${VERVE_WEB_SHADERS})
add_dependencies(vpreview web_shaders)
target_compile_definitions(vpreview PRIVATE VERVE_WEB_DIR="${PROJECT_SOURCE_DIR}/web"
                                            VERVE_WEB_SHADERS="${VERVE_WEB_SHADERS}")

# Frame timings for scripts/bench/runtime (not run by ctest).
add_executable(vpreview_bench bench_main.cpp)
target_link_libraries(vpreview_bench PRIVATE verve::runtime CLI11::CLI11)
verve_target_defaults(vpreview_bench)
set_target_properties(vpreview_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
