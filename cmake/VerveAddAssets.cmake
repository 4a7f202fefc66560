# verve_add_assets(TARGET <name> SOURCES <asset.gltf|asset.glb>... OUTPUT_DIR <dir> [OPTIONS <arg>...])
#
# One custom command per asset: <OUTPUT_DIR>/<asset name>.vmesh from gl_asset_gen, with a depfile,
# so the asset is rebuilt when its .gltf/.glb, any .bin or texture it reads, or gl_asset_gen
# itself changes, and only then. OPTIONS are passed to every compilation (e.g. --max-texture-size
# 1024). A custom target <name> (part of ALL) depends on every output; the list of outputs is in
# its VERVE_ASSET_OUTPUTS property. Relative SOURCES are relative to the current source directory,
# a relative OUTPUT_DIR to the current binary directory. Needs a generator with DEPFILE support
# for add_custom_command (Ninja; Makefiles since CMake 3.20).
include_guard(GLOBAL)

function(verve_add_assets)
  cmake_parse_arguments(ARG "" "TARGET;OUTPUT_DIR" "SOURCES;OPTIONS" ${ARGN})
  if(NOT ARG_TARGET OR NOT ARG_SOURCES OR NOT ARG_OUTPUT_DIR)
    message(FATAL_ERROR "verve_add_assets: TARGET, SOURCES and OUTPUT_DIR are required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "verve_add_assets: unknown arguments: ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TARGET verve::gl_asset_gen)
    message(FATAL_ERROR "verve_add_assets: verve::gl_asset_gen is not installed in this verve_assets package")
  endif()
  get_filename_component(out_dir "${ARG_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  file(MAKE_DIRECTORY "${out_dir}")
  set(outputs "")
  set(names "")
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(input "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    get_filename_component(name "${source}" NAME_WLE)
    if(name IN_LIST names)
      message(FATAL_ERROR "verve_add_assets: two sources are named '${name}'; their outputs would collide")
    endif()
    list(APPEND names "${name}")
    set(output "${out_dir}/${name}.vmesh")
    add_custom_command(
      OUTPUT "${output}"
      COMMAND verve::gl_asset_gen "${input}" -o "${output}" --depfile "${output}.d" ${ARG_OPTIONS}
      DEPENDS "${input}" "$<TARGET_FILE:verve::gl_asset_gen>"
      DEPFILE "${output}.d"
      COMMENT "gl_asset_gen ${name}"
      VERBATIM)
    list(APPEND outputs "${output}")
  endforeach()
  add_custom_target(${ARG_TARGET} ALL DEPENDS ${outputs})
  set_target_properties(${ARG_TARGET} PROPERTIES VERVE_ASSET_OUTPUTS "${outputs}")
endfunction()
