# gen_demo_hdr: HDR/EXR (or the built-in studio) -> .venv prefiltered image-based lighting.
# The library verve::gen_demo_hdr holds every stage; gen_demo_hdr (main.cpp) only parses the
# command line; gen_demo_hdr_bench sweeps sample counts for scripts/bench/ibl.
option(GL_IBL_FAST "Build the demo environment with the fast IBL sample counts (same .venv format)" OFF)

verve_require_config(TBB libtbb-dev)
# OpenImageIO's CMake config is unusable on Debian 12 without openimageio-tools (it references
# /usr/bin/iconvert) and lists /usr/include/opencv4: its pkg-config file has neither problem.
verve_require_pkgconfig(OpenImageIO OpenImageIO libopenimageio-dev)
verve_require_pkgconfig(OpenColorIO OpenColorIO libopencolorio-dev)  # its CMake config is broken on Debian 12

verve_add_library(verve_gen_demo_hdr gen_demo_hdr
  SOURCES
    src/cube.cpp
    src/ggx.cpp
    src/sh.cpp
    src/image.cpp
    src/projection.cpp
    src/procedural.cpp
    src/prefilter.cpp
  PUBLIC_LIBS verve::formats TBB::tbb)  # public: callers limit threads with tbb::task_arena
target_sources(verve_gen_demo_hdr PRIVATE
    src/colorspace.cpp
    src/load.cpp
    src/dfg.cpp
    src/reference.cpp
    src/pipeline.cpp
    src/report.cpp
    src/tool.cpp)
target_link_libraries(verve_gen_demo_hdr PRIVATE PkgConfig::OpenImageIO PkgConfig::OpenColorIO nlohmann_json::nlohmann_json)

verve_add_tool(gen_demo_hdr SOURCES main.cpp LIBS verve::gen_demo_hdr CLI11::CLI11)
if(GL_IBL_FAST)
  target_compile_definitions(gen_demo_hdr PRIVATE VERVE_GL_IBL_FAST=1)
endif()

# Error-against-time sweeps for scripts/bench/ibl (not run by ctest).
add_executable(gen_demo_hdr_bench bench_main.cpp)
target_link_libraries(gen_demo_hdr_bench PRIVATE verve::gen_demo_hdr CLI11::CLI11)
verve_target_defaults(gen_demo_hdr_bench)
