# The installed package at work: installs this build into a scratch prefix and builds the example
# consumer project (example/) with CMake and Ninja against it (run_example.sh says what is checked).
if(TARGET gl_asset_gen)
  find_program(VERVE_NINJA_EXE ninja)
  if(VERVE_NINJA_EXE)
    add_test(NAME build_integration.cmake_ninja_example
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_example.sh "${PROJECT_BINARY_DIR}"
              "${CMAKE_CURRENT_SOURCE_DIR}/example" "${CMAKE_CURRENT_BINARY_DIR}/work" "${CMAKE_COMMAND}")
    set_tests_properties(build_integration.cmake_ninja_example PROPERTIES LABELS conformance TIMEOUT 300)
  endif()
endif()
