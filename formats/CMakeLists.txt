# formats/: the reader/writer library of .vmesh, .venv and ltc.bin, the shared diagnostics, and
# the vinspect tool. Every other part links verve::formats.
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
    src/venv.cpp
    src/dfg.cpp
    src/ltc.cpp
    src/diagnostics.cpp
  PRIVATE_LIBS PkgConfig::xxhash Imath::Imath)

add_subdirectory(vinspect)
