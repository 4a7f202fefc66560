# formats/: the reader/writer library of .vmesh, .venv and ltc.bin, and the vinspect tool. Every
# other part links verve::formats (and through it verve::common: Expected, the diagnostics).
# meshoptimizer: the vertex and index codecs of compact vmesh geometry (1.1).
verve_require_config(meshoptimizer libmeshoptimizer-dev)
# TBB: the writer meshopt-codes streams in parallel (vmesh_venc.cpp).
verve_require_config(TBB libtbb-dev)
verve_add_library(verve_formats formats
  SOURCES
    src/error.cpp
    src/container.cpp
    src/chunk_rules.cpp
    src/file_io.cpp
    src/half.cpp
    src/string_table.cpp
    src/vmesh_model.cpp
    src/vmesh_layout.cpp
    src/vmesh_write.cpp
    src/vmesh_read.cpp
    src/vmesh_quantize.cpp
    src/vmesh_coding.cpp
    src/vmesh_venc.cpp
    src/vmesh_morph.cpp
    src/texture_codec_png.cpp
    src/texture_codec_webp.cpp
    src/texture_mips.cpp
    src/venv.cpp
    src/dfg.cpp
    src/ltc.cpp
  PUBLIC_LIBS verve::common Imath::Imath  # Imath: verve/formats/half.h inlines its float-to-half
  PRIVATE_LIBS PkgConfig::xxhash meshoptimizer::meshoptimizer TBB::tbb PkgConfig::webp PkgConfig::png)

add_subdirectory(vinspect)
