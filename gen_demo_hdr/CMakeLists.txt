# gen_demo_hdr: HDR/EXR (or the built-in studio) -> .venv prefiltered image-based lighting.
# The library verve::gen_demo_hdr holds every stage; gen_demo_hdr (main.cpp) only parses the
# command line; gen_demo_hdr_bench sweeps sample counts for scripts/bench/ibl.
option(GL_IBL_FAST "Build the demo environment with the fast IBL sample counts (same .venv format)" OFF)

verve_require_config(TBB libtbb-dev)
# OpenImageIO's CMake config is unusable on Debian 12 without openimageio-tools (it references
# /usr/bin/iconvert) and lists /usr/include/opencv4: its pkg-config file has neither problem.
verve_require_pkgconfig(OpenImageIO OpenImageIO libopenimageio-dev)
verve_require_pkgconfig(OpenColorIO OpenColorIO libopencolorio-dev)  # its CMake config is broken on Debian 12
verve_require_pkgconfig(OpenEXR OpenEXR libopenexr-dev)  # .exr inputs without OpenImageIO (exr.h)

verve_add_library(verve_gen_demo_hdr gen_demo_hdr
  SOURCES
    src/cube.cpp
    src/ggx.cpp
    src/sh.cpp
    src/image.cpp
    src/projection.cpp
    src/procedural.cpp
    src/prefilter.cpp
    src/brute.cpp
    src/colorspace.cpp
    src/rgbe.cpp
    src/exr.cpp
    src/exr_layout.cpp
    src/io_loader.cpp
    src/load.cpp
    src/dfg.cpp
    src/reference.cpp
    src/pipeline.cpp
    src/report.cpp
    src/tool.cpp
  PUBLIC_LIBS verve::formats TBB::tbb  # public: callers limit threads with tbb::task_arena
  PRIVATE_LIBS nlohmann_json::nlohmann_json PkgConfig::OpenEXR ${CMAKE_DL_LIBS})

# The DFG table is integrated once at build time (dfg_table_gen.cpp says why) and embedded.
add_executable(gen_demo_hdr_dfg_table dfg_table_gen.cpp)
target_link_libraries(gen_demo_hdr_dfg_table PRIVATE verve::formats)
verve_target_defaults(gen_demo_hdr_dfg_table)
set(VERVE_DFG_TABLE_INC ${CMAKE_CURRENT_BINARY_DIR}/generated/dfg_table.inc)
add_custom_command(OUTPUT ${VERVE_DFG_TABLE_INC}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND gen_demo_hdr_dfg_table ${VERVE_DFG_TABLE_INC}
  DEPENDS gen_demo_hdr_dfg_table
  COMMENT "Integrating the DFG table (formats/dfg.h)" VERBATIM)
target_sources(verve_gen_demo_hdr PRIVATE ${VERVE_DFG_TABLE_INC})
target_include_directories(verve_gen_demo_hdr PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# OpenImageIO and OpenColorIO live in a module loaded on first use (src/io_module.h says why).
add_library(verve_gen_demo_hdr_io MODULE src/io_module_oiio.cpp)
target_link_libraries(verve_gen_demo_hdr_io PRIVATE PkgConfig::OpenImageIO PkgConfig::OpenColorIO)
set_target_properties(verve_gen_demo_hdr_io PROPERTIES PREFIX "lib" OUTPUT_NAME verve_gen_demo_hdr_io
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin" CXX_VISIBILITY_PRESET hidden)
verve_target_defaults(verve_gen_demo_hdr_io)
install(TARGETS verve_gen_demo_hdr_io LIBRARY DESTINATION lib/verve-assets)
add_dependencies(verve_gen_demo_hdr verve_gen_demo_hdr_io)
target_compile_definitions(verve_gen_demo_hdr PRIVATE
  VERVE_GEN_DEMO_HDR_IO_MODULE_PATH="$<TARGET_FILE:verve_gen_demo_hdr_io>")

verve_add_tool(gen_demo_hdr SOURCES main.cpp LIBS verve::gen_demo_hdr CLI11::CLI11)
if(GL_IBL_FAST)
  target_compile_definitions(gen_demo_hdr PRIVATE VERVE_GL_IBL_FAST=1)
endif()

# Error-against-time sweeps for scripts/bench/ibl (not run by ctest).
add_executable(gen_demo_hdr_bench bench_main.cpp)
target_link_libraries(gen_demo_hdr_bench PRIVATE verve::gen_demo_hdr CLI11::CLI11)
verve_target_defaults(gen_demo_hdr_bench)
