# libFuzzer targets, one per reader (clang, -DVERVE_FUZZ=ON). scripts/fuzz builds and runs them
# from seeds written by write_fuzz_seeds (valid sample files of each format).
add_library(verve_fuzz_samples STATIC ../formats/samples.cpp)
target_include_directories(verve_fuzz_samples PUBLIC ../formats)
target_link_libraries(verve_fuzz_samples PUBLIC verve::formats)

add_executable(write_fuzz_seeds ../formats/write_samples_main.cpp)
target_link_libraries(write_fuzz_seeds PRIVATE verve_fuzz_samples)

foreach(reader vmesh venv ltc)
  add_executable(fuzz_${reader} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE VERVE_FUZZ_FORMAT=${reader})
  target_link_libraries(fuzz_${reader} PRIVATE verve::inspect)
  target_include_directories(fuzz_${reader} PRIVATE ../formats)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  verve_target_defaults(fuzz_${reader})
endforeach()

# gen_demo_hdr's RGBE (.hdr) reader: its one source file, built here whatever VERVE_TOOLS says, so
# the fuzz build needs neither the rest of gen_demo_hdr nor OpenImageIO (CI's time budget).
# TBB: the decoder's scanline bands run as tasks.
verve_require_config(TBB libtbb-dev)
add_executable(fuzz_rgbe fuzz_rgbe.cpp ${PROJECT_SOURCE_DIR}/gen_demo_hdr/src/rgbe.cpp)
target_include_directories(fuzz_rgbe PRIVATE ${PROJECT_SOURCE_DIR}/gen_demo_hdr/include)
target_link_libraries(fuzz_rgbe PRIVATE TBB::tbb)
target_link_options(fuzz_rgbe PRIVATE -fsanitize=fuzzer)
verve_target_defaults(fuzz_rgbe)

# gen_demo_hdr's OpenEXR reader and its layout checks: their sources (and the two the reader's
# metadata needs) built here like fuzz_rgbe's, without OpenImageIO. write_exr_seeds writes its
# seeds with OpenEXR (scripts/fuzz), so no binary corpus is committed.
if(NOT TARGET PkgConfig::OpenEXR)
  verve_require_pkgconfig(OpenEXR OpenEXR libopenexr-dev)
endif()
if(NOT TARGET TBB::tbb)
  verve_require_config(TBB libtbb-dev)
endif()
set(VERVE_GEN_DEMO_HDR_DIR ${PROJECT_SOURCE_DIR}/gen_demo_hdr)
add_executable(fuzz_exr fuzz_exr.cpp ${VERVE_GEN_DEMO_HDR_DIR}/src/exr.cpp ${VERVE_GEN_DEMO_HDR_DIR}/src/exr_layout.cpp
  ${VERVE_GEN_DEMO_HDR_DIR}/src/colorspace.cpp ${VERVE_GEN_DEMO_HDR_DIR}/src/io_loader.cpp)
target_include_directories(fuzz_exr PRIVATE ${VERVE_GEN_DEMO_HDR_DIR}/include ${VERVE_GEN_DEMO_HDR_DIR}/src)
target_link_libraries(fuzz_exr PRIVATE verve::formats PkgConfig::OpenEXR TBB::tbb ${CMAKE_DL_LIBS})
target_link_options(fuzz_exr PRIVATE -fsanitize=fuzzer)
verve_target_defaults(fuzz_exr)
add_executable(write_exr_seeds write_exr_seeds.cpp)
target_link_libraries(write_exr_seeds PRIVATE PkgConfig::OpenEXR)
verve_target_defaults(write_exr_seeds)

# gl_asset_gen's decoding path (Draco, meshopt), when gl_asset_gen is part of the build.
if(TARGET verve_gl_asset_gen)
  find_package(meshoptimizer CONFIG REQUIRED)
  find_package(draco CONFIG REQUIRED)
  add_executable(fuzz_decompress fuzz_decompress.cpp)
  target_link_libraries(fuzz_decompress PRIVATE verve::gl_asset_gen nlohmann_json::nlohmann_json)
  target_link_options(fuzz_decompress PRIVATE -fsanitize=fuzzer)
  verve_target_defaults(fuzz_decompress)
  add_executable(write_decompress_seeds write_decompress_seeds.cpp)
  target_link_libraries(write_decompress_seeds PRIVATE meshoptimizer::meshoptimizer draco::draco)
  verve_target_defaults(write_decompress_seeds)
endif()

# gl_asset_gen's whole front end (load, validate, compile to bytes), when gl_asset_gen is built.
if(TARGET verve_gl_asset_gen)
  add_executable(fuzz_gltf fuzz_gltf.cpp)
  target_link_libraries(fuzz_gltf PRIVATE verve::gl_asset_gen)
  target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer)
  verve_target_defaults(fuzz_gltf)
endif()
