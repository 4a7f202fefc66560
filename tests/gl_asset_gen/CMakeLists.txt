# gl_asset_gen tests. unit: self-contained stages; conformance: the shared corpus (skipped with a
# message when ../shared/corpus is absent).
verve_require_config(meshoptimizer libmeshoptimizer-dev)  # triangle_order_test compares with it
verve_add_catch_test(gl_asset_gen_unit_tests LABEL unit
  SOURCES accessors_test.cpp primitives_test.cpp bake_transforms_test.cpp tangents_test.cpp
          materials_test.cpp validate_test.cpp validate_skins_test.cpp textures_test.cpp texture_encode_test.cpp compile_test.cpp submesh_merge_test.cpp samples_test.cpp output_revision_test.cpp
          robustness_test.cpp triangle_order_test.cpp spec_gloss_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)

# The stage folders' layer order (gl_asset_gen/layers.txt) against every include: reads the
# sources, links nothing of gl_asset_gen's library.
verve_add_catch_test(gl_asset_gen_layers_tests LABEL unit
  SOURCES layers_test.cpp
  LIBS verve::formats)

verve_add_catch_test(gl_asset_gen_conformance_tests LABEL conformance
  SOURCES conformance_test.cpp baking_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
if(TARGET vinspect)
  target_compile_definitions(gl_asset_gen_conformance_tests PRIVATE VINSPECT_EXE="$<TARGET_FILE:vinspect>")
  add_dependencies(gl_asset_gen_conformance_tests vinspect)
endif()

verve_add_catch_test(gl_asset_gen_golden_tests LABEL golden
  SOURCES tangents_reference_test.cpp
  LIBS verve::gl_asset_gen)

verve_add_catch_test(gl_asset_gen_cli_tests LABEL unit
  SOURCES cli_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
target_compile_definitions(gl_asset_gen_cli_tests PRIVATE GL_ASSET_GEN_EXE="$<TARGET_FILE:gl_asset_gen>")
add_dependencies(gl_asset_gen_cli_tests gl_asset_gen)

# A real 16384^2 texture through the tool (about 1 GB and 9 s in Release): not in the sanitizer
# tree, where its shadow memory and time would not fit CI (formats_texture_tests try hostile
# 16384^2 PNG and WebP headers there). It writes its PNG with zlib and its JPEG with libjpeg, not
# the code under test.
find_package(ZLIB REQUIRED)
verve_add_catch_test(gl_asset_gen_huge_texture_tests LABEL unit NOT_SANITIZED
  SOURCES huge_texture_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json ZLIB::ZLIB PkgConfig::jpeg)
target_compile_definitions(gl_asset_gen_huge_texture_tests PRIVATE GL_ASSET_GEN_EXE="$<TARGET_FILE:gl_asset_gen>")
add_dependencies(gl_asset_gen_huge_texture_tests gl_asset_gen)

# Build systems and untrusted input (issue 5): depfiles, batch, determinism, the URI sandbox and
# the memory limit; the CLI tests run the real executable (and ninja and make where installed).
verve_add_catch_test(gl_asset_gen_buildsys_tests LABEL unit
  SOURCES sandbox_test.cpp memory_estimate_test.cpp depfile_test.cpp batch_test.cpp batch_shards_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
verve_add_catch_test(gl_asset_gen_buildsys_cli_tests LABEL unit
  SOURCES buildsys_cli_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
target_compile_definitions(gl_asset_gen_buildsys_cli_tests PRIVATE GL_ASSET_GEN_EXE="$<TARGET_FILE:gl_asset_gen>")
add_dependencies(gl_asset_gen_buildsys_cli_tests gl_asset_gen)
verve_add_catch_test(gl_asset_gen_buildsys_conformance_tests LABEL conformance
  SOURCES determinism_corpus_test.cpp
  LIBS verve::gl_asset_gen)
target_compile_definitions(gl_asset_gen_buildsys_conformance_tests PRIVATE GL_ASSET_GEN_EXE="$<TARGET_FILE:gl_asset_gen>")
add_dependencies(gl_asset_gen_buildsys_conformance_tests gl_asset_gen)

# Morph targets and GPU instancing (issue 4), against morph_reference.h's independent reader.
verve_add_catch_test(gl_asset_gen_morph_instancing_tests LABEL unit
  SOURCES morph_test.cpp instancing_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
verve_add_catch_test(gl_asset_gen_morph_instancing_conformance_tests LABEL conformance
  SOURCES morph_corpus_test.cpp instancing_corpus_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)

# gl_asset_gen validate against glTF-Validator's own fixtures and expected reports (in process).
verve_add_catch_test(gl_asset_gen_validate_conformance_tests LABEL conformance
  SOURCES validate_conformance_test.cpp validate_cli_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
target_compile_definitions(gl_asset_gen_validate_conformance_tests PRIVATE GL_ASSET_GEN_EXE="$<TARGET_FILE:gl_asset_gen>")
add_dependencies(gl_asset_gen_validate_conformance_tests gl_asset_gen)

# Compressed inputs and skins (issue 4): our own streams and scenes against independent references;
# the corpus against glTF-Transform's decode (npm, at test time; skipped without node).
# libdraco.so exports a tinygltf of its own (another version, another struct layout): tinygltf must
# come first on every link line, or the loader runs Draco's copy (gl_asset_gen/CMakeLists.txt).
verve_require_config(TinyGLTF libtinygltf-dev)
verve_require_config(meshoptimizer libmeshoptimizer-dev)
verve_require_config(draco libdraco-dev)
verve_add_catch_test(gl_asset_gen_compressed_skin_tests LABEL unit
  SOURCES compressed_test.cpp skin_test.cpp
  LIBS verve::gl_asset_gen TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer draco::draco)
verve_add_catch_test(gl_asset_gen_compressed_conformance_tests LABEL conformance
  SOURCES compressed_corpus_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)

# Scale-out (issue 19): a library converted by a throwaway Slurm cluster, and every emitted Ninja
# action run in a bubblewrap sandbox of its declared inputs (scripts/scale/).
verve_add_catch_test(gl_asset_gen_scale_tests LABEL scale COST 60
  SOURCES slurm_cluster_test.cpp hermetic_actions_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json)
target_compile_definitions(gl_asset_gen_scale_tests PRIVATE GL_ASSET_GEN_EXE="$<TARGET_FILE:gl_asset_gen>")
add_dependencies(gl_asset_gen_scale_tests gl_asset_gen)

# The compact geometry stage (--geometry) through the pipeline (TBB: arenas of 1 and 2 threads).
verve_require_config(TBB libtbb-dev)
verve_add_catch_test(gl_asset_gen_geometry_tests LABEL unit
  SOURCES geometry_encode_test.cpp
  LIBS verve::gl_asset_gen nlohmann_json::nlohmann_json TBB::tbb)
