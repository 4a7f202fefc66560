# Catch2 v2 tests run by ctest. Labels: unit (fast, self-contained), conformance (third-party
# data under ../shared/corpus, skipped with a message when absent), golden (reference outputs
# compared with a tolerance).
include(Catch)

# One compiled Catch2 main for every test executable (it is the slow part to compile).
add_library(verve_catch_main OBJECT catch_main.cpp)
target_link_libraries(verve_catch_main PUBLIC Catch2::Catch2)

# Paths the tests read: our sources (docs, sample inputs) and the shared corpus, if present.
set(VERVE_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "Third-party test corpus")
add_library(verve_test_support INTERFACE)
target_include_directories(verve_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(verve_test_support INTERFACE
  VERVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VERVE_CORPUS_DIR="${VERVE_CORPUS_DIR}"
  VERVE_BINARY_DIR="${PROJECT_BINARY_DIR}")

# verve_add_catch_test(<name> LABEL <label> SOURCES ... [LIBS ...] [NOT_SANITIZED]):
# a test executable whose Catch2 test cases each become a ctest test with that label.
# NOT_SANITIZED: a unit test that the sanitizer tree leaves out (it is run by the Release tree).
# COST <seconds>: each case's rough run time, for the long ones: ctest -j starts them first.
function(verve_add_catch_test name)
  cmake_parse_arguments(ARG "NOT_SANITIZED" "LABEL;COST" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  # The sanitizer tree runs only the unit tests (scripts/test), so the others are not built there
  # by default (CI's time budget); ctest -L unit ignores the placeholders Catch leaves for them,
  # whose label is not unit there.
  if(VERVE_SANITIZE AND (NOT ARG_LABEL STREQUAL "unit" OR ARG_NOT_SANITIZED))
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
    if(ARG_LABEL STREQUAL "unit")
      set(ARG_LABEL "not_sanitized")
    endif()
  endif()
  target_link_libraries(${name} PRIVATE verve_catch_main verve_test_support Catch2::Catch2 ${ARG_LIBS})
  verve_target_defaults(${name})
  # The test code itself at -O1 in a Release tree: the libraries under test keep -O3, and the tests'
  # own translation units (Catch2 assertions, JSON documents built inline) compile about a quarter
  # faster (CI's budget).
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  catch_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} COST ${ARG_COST}
                       WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  # A second label names the part (tests/<part>/...), so `ctest -L gl_asset_gen` selects one tool's
  # tests. Catch's discovery flattens a list given as PROPERTIES, so both labels are set again by
  # an include file that ctest reads after the discovered list (<target>_TESTS).
  file(RELATIVE_PATH part_dir ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  string(REGEX REPLACE "/.*" "" part "${part_dir}")
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_part_label.cmake)
  file(WRITE ${label_file}
       "foreach(t IN LISTS ${name}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARG_LABEL};${part}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endfunction()

add_subdirectory(common)
add_subdirectory(formats)
foreach(part IN LISTS VERVE_TOOLS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
# web/'s tests compile samples, environments and LTC tables and compare with vpreview: all four parts.
set(web_parts_built TRUE)
foreach(part IN ITEMS gl_asset_gen gen_demo_hdr ltc_fit runtime)
  if(NOT part IN_LIST VERVE_TOOLS)
    set(web_parts_built FALSE)
  endif()
endforeach()
if(web_parts_built)
  add_subdirectory(web)  # web/ in node and headless Chromium, against runtime/ and vinspect
endif()
add_subdirectory(cli)  # every tool's command line against golden output (cases/*.json)
add_subdirectory(build_integration)  # the installed CMake package, used by an example project
