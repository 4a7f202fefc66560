# Data-driven golden tests of every tool's command line (cases/*.json, one ctest test each, label
# unit): exit code, standard output and standard error of quick runs, no rendering.
verve_add_catch_test(cli_golden_tests LABEL unit NOT_SANITIZED
  SOURCES cli_golden_test.cpp cli_case.cpp
  LIBS nlohmann_json::nlohmann_json)
# The tools by CMake's target paths, the ones this tree builds (a case naming another is not registered).
foreach(tool IN ITEMS gl_asset_gen gen_demo_hdr ltc_fit vinspect vpreview)
  if(TARGET ${tool})
    string(TOUPPER "${tool}_EXE" define)
    target_compile_definitions(cli_golden_tests PRIVATE ${define}="$<TARGET_FILE:${tool}>")
    add_dependencies(cli_golden_tests ${tool})
  endif()
endforeach()
# The cases are registered when the executable starts, and ctest learns them when it is linked:
# relink (and so list them again) when a case file is added or changed.
file(GLOB cli_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.json)
set_property(TARGET cli_golden_tests APPEND PROPERTY LINK_DEPENDS ${cli_cases})
