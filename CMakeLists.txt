# verve-assets: an offline asset compiler suite for real-time PBR on WebGL2.
# Top level only wires the parts together; each part's CMakeLists.txt owns its targets.
cmake_minimum_required(VERSION 3.25)
project(verve_assets VERSION 0.1.0 DESCRIPTION "Asset compilers for the verve.gl renderer" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VERVE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(VERVE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VERVE_FUZZ "Build the libFuzzer targets under tests/fuzz (needs clang)" OFF)
option(VERVE_BUILD_TESTS "Build the Catch2 test suite" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VerveTargetDefaults)
include(VerveDependencies)

# common/ first: Expected, diagnostics, exit codes, CLI rules, module loading, small math (no formats).
add_subdirectory(common)
add_subdirectory(formats)
# The tools, each a library with a thin main; a part joins the build once it has a CMakeLists.txt.
set(VERVE_TOOLS "gl_asset_gen;gen_demo_hdr;ltc_fit;runtime" CACHE STRING
    "The parts to build besides formats/ (all by default)")
foreach(part IN LISTS VERVE_TOOLS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

if(VERVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VERVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The installed package: `cmake --install` puts the tools in bin/ (gl_asset_gen's image module in
# lib/verve-assets/) and a CMake package in lib/cmake/verve_assets, so that find_package(verve_assets)
# gives the tools as imported executables and verve_add_assets() (docs/build-integration.md).
set(VERVE_INSTALLED_TOOLS "")
foreach(tool gl_asset_gen gen_demo_hdr ltc_fit vinspect vpreview)
  if(TARGET ${tool})
    list(APPEND VERVE_INSTALLED_TOOLS ${tool})
  endif()
endforeach()
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/verve_assetsConfig.cmake.in
  "${PROJECT_BINARY_DIR}/verve_assetsConfig.cmake" INSTALL_DESTINATION lib/cmake/verve_assets)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/verve_assetsConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/verve_assetsConfig.cmake" "${PROJECT_BINARY_DIR}/verve_assetsConfigVersion.cmake"
  cmake/VerveAddAssets.cmake DESTINATION lib/cmake/verve_assets)
