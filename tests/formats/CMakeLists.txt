add_library(verve_format_samples STATIC samples.cpp)
target_link_libraries(verve_format_samples PUBLIC verve::formats)
target_include_directories(verve_format_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
verve_target_defaults(verve_format_samples)

verve_add_catch_test(formats_unit_tests LABEL unit
  SOURCES container_test.cpp vmesh_test.cpp vmesh_geometry_test.cpp vmesh_morph_test.cpp venv_test.cpp ltc_test.cpp corruption_test.cpp
          file_io_test.cpp diagnostics_test.cpp docs_test.cpp test_names_test.cpp
  LIBS verve_format_samples)
# Each of these reads its format through `using namespace verve::<format>` (read, write, ...):
# compiled on their own in a unity build, where the others' names would make the calls ambiguous.
set_source_files_properties(venv_test.cpp ltc_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# Texture level encodings (PNG, WebP) and the mip filter (issue 14, textures).
verve_add_catch_test(formats_texture_tests LABEL unit
  SOURCES texture_codec_test.cpp vmesh_sharing_test.cpp
  LIBS verve_format_samples)

verve_add_catch_test(vinspect_tests LABEL unit
  SOURCES vinspect_test.cpp
  LIBS verve_format_samples verve::inspect)
target_compile_definitions(vinspect_tests PRIVATE VINSPECT_EXE="$<TARGET_FILE:vinspect>")
add_dependencies(vinspect_tests vinspect)

# Writes the sample files (fuzz seeds, hand inspection): samples_writer OUT_DIR
add_executable(write_format_samples write_samples_main.cpp)
target_link_libraries(write_format_samples PRIVATE verve_format_samples)
verve_target_defaults(write_format_samples)

# The catalogue of our diagnostic codes (docs/diagnostics.md, "## Codes") against every tool's
# sources and the web library's: reads source files only, links nothing of the project.
verve_add_catch_test(diagnostic_catalogue_tests LABEL unit SOURCES diagnostic_catalogue_test.cpp)
