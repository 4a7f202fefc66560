# One place that decides how every verve target is compiled: warnings, -Werror in CI,
# sanitizers. No -ffast-math anywhere: our results are compared against references.
include_guard(GLOBAL)

if(VERVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VERVE_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++ "
                        "(Debian packages 'clang' and 'libclang-rt-14-dev')")
  endif()
  # Everything is instrumented for coverage; only the fuzz targets link libFuzzer's main. Debug
  # information is the build type's (scripts/build: -g1, line tables for the reports): full -g
  # here made the sanitizer tree's compile much slower (CI's budget).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(VERVE_SANITIZE)
  # Applied to every target (and so to every translation unit a sanitized test links).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# verve_target_defaults(<target>): warnings (and -Werror when VERVE_WERROR) for one of our targets.
function(verve_target_defaults target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wshadow -Wpedantic -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports false -Wrestrict positives inside std::string's operator+ at -O2
    # (GCC bug 105329, fixed in 13); they are not in our code.
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(VERVE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # With ASan, GCC 12 reports false -Wmaybe-uninitialized positives inside <regex> and <optional>.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(VERVE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# verve_add_library(<name> <alias> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...]):
# a static library of ours, with its public include/ folder and the verve:: alias.
function(verve_add_library name alias)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(verve::${alias} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  verve_target_defaults(${name})
endfunction()

# verve_add_tool(<name> SOURCES ... LIBS ...): a thin command-line front end over a library.
function(verve_add_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  verve_target_defaults(${name})
  # All tools side by side in <build>/bin, where scripts/demo and the tests find them.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()
