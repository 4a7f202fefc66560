# Tests of runtime/: the stream, variants, culling and parsing without GL (unit), the GL replay
# on Mesa's surfaceless EGL at 128x128 or less (physics and goldens), the corpus (conformance).
# verve_use_gl_asset_gen(<test>): the test runs this build's gl_asset_gen (compiled_samples.h); empty,
# and so a failing test, when VERVE_TOOLS leaves gl_asset_gen out.
function(verve_use_gl_asset_gen test)
  target_compile_definitions(${test} PRIVATE
    VERVE_GL_ASSET_GEN_EXE="$<$<TARGET_EXISTS:gl_asset_gen>:$<TARGET_FILE:gl_asset_gen>>")
  if(TARGET gl_asset_gen)
    add_dependencies(${test} gl_asset_gen)
  endif()
endfunction()

add_library(verve_runtime_test_scenes STATIC test_scenes.cpp)
target_link_libraries(verve_runtime_test_scenes PUBLIC verve::formats)
verve_target_defaults(verve_runtime_test_scenes)

verve_add_catch_test(runtime_unit_tests LABEL unit
  SOURCES stream_test.cpp shadow_plan_test.cpp shader_variant_test.cpp cull_test.cpp options_test.cpp dfg_test.cpp scene_test.cpp image_test.cpp morph_test.cpp
  LIBS verve::runtime verve_runtime_test_scenes)

verve_add_catch_test(runtime_render_tests LABEL unit
  SOURCES render_test.cpp furnace_test.cpp area_light_test.cpp shadow_render_test.cpp gpu_memory_test.cpp
  LIBS verve::runtime verve_runtime_test_scenes)

verve_add_catch_test(runtime_golden_tests LABEL golden
  SOURCES golden_test.cpp
  LIBS verve::runtime verve_runtime_test_scenes)
verve_use_gl_asset_gen(runtime_golden_tests)

verve_add_catch_test(runtime_corpus_tests LABEL conformance
  SOURCES corpus_test.cpp compact_preview_test.cpp
  LIBS verve::runtime)
target_compile_definitions(runtime_corpus_tests PRIVATE VPREVIEW_EXE="$<TARGET_FILE:vpreview>")
add_dependencies(runtime_corpus_tests vpreview)
verve_use_gl_asset_gen(runtime_corpus_tests)

# The vpreview command line: the Release tree only. Each case starts vpreview processes that
# rasterise on llvmpipe (half of the unit label's time); under the sanitizers they would take
# minutes of CI's budget for the command-line parsing the in-process tests above already cover.
verve_add_catch_test(runtime_vpreview_tests LABEL unit NOT_SANITIZED
  SOURCES vpreview_test.cpp
  LIBS verve::runtime verve_runtime_test_scenes)
target_compile_definitions(runtime_vpreview_tests PRIVATE VPREVIEW_EXE="$<TARGET_FILE:vpreview>")
add_dependencies(runtime_vpreview_tests vpreview)

# Writes the test scenes as files (scripts/bench/runtime, hand inspection): write_runtime_scenes OUT_DIR
add_executable(write_runtime_scenes write_scenes_main.cpp)
target_link_libraries(write_runtime_scenes PRIVATE verve_runtime_test_scenes)
verve_target_defaults(write_runtime_scenes)
