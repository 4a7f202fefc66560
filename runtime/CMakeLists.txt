# runtime/: loads .vmesh/.venv/ltc.bin, builds the draw-command stream and replays it on headless
# OpenGL ES 3.0 (Mesa EGL, surfaceless platform). Library verve::runtime, thin main vpreview.
# CMake 3.25's FindOpenGL has no GLES3 component: EGL and GLESv2 come through pkg-config.
verve_require_pkgconfig(EGL egl libegl-dev)
verve_require_pkgconfig(GLESv2 glesv2 libgles-dev)

# The GLSL ES 3.00 sources (runtime/shaders/*.glsl), one copy for both runtimes: embedded here as
# C++ constants (runtime/src/shaders.h) and exported for the web library by vshader_export below.
set(VERVE_GLSL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
set(VERVE_GLSL_STAGES
  kVertexShader=vertex.vert.glsl kPbrFragment=pbr.frag.glsl kShadowFragment=shadow.frag.glsl
  kPickFragment=pick.frag.glsl kPointDistanceFragment=point_distance.frag.glsl
  kPrepassFragment=prepass.frag.glsl kBackgroundVertex=background.vert.glsl
  kBackgroundFragment=background.frag.glsl)
file(GLOB VERVE_GLSL_FILES CONFIGURE_DEPENDS ${VERVE_GLSL_DIR}/*.glsl)
set(VERVE_GLSL_CPP ${CMAKE_CURRENT_BINARY_DIR}/glsl_sources.cpp)
string(JOIN "," VERVE_GLSL_STAGE_ARG ${VERVE_GLSL_STAGES})
add_custom_command(OUTPUT ${VERVE_GLSL_CPP}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${VERVE_GLSL_DIR} -DSTAGES=${VERVE_GLSL_STAGE_ARG}
          -DOUTPUT=${VERVE_GLSL_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_glsl.cmake
  DEPENDS ${VERVE_GLSL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_glsl.cmake
  COMMENT "Embedding the GLSL sources (runtime/shaders/*.glsl)"
  VERBATIM)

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
    ${VERVE_GLSL_CPP}
    src/egl_context.cpp
    src/gl_program.cpp
    src/gl_scene.cpp
    src/shadow_atlases.cpp
    src/prepass.cpp
    src/renderer.cpp
    src/image.cpp
    src/preview.cpp
  PUBLIC_LIBS verve::formats
  PRIVATE_LIBS PkgConfig::EGL PkgConfig::GLESv2)

# glsl_sources.cpp (in the build tree) includes src/shaders.h.
target_include_directories(verve_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

verve_add_tool(vpreview SOURCES main.cpp webgl2_backend.cpp LIBS verve::runtime CLI11::CLI11 nlohmann_json::nlohmann_json)

# The shader texts (the embedded runtime/shaders/*.glsl) and variant defines for the web library
# (web/src/shaders.js). <build>/web/shaders.json is what the browser fetches.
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
