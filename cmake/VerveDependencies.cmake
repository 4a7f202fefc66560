# Every third-party dependency is a Debian 12 package (scripts/setup installs them).
# Each is found through its CMake package config, or pkg-config where Debian ships no usable
# config; a missing one stops the configure step with the package to install.
include_guard(GLOBAL)
find_package(PkgConfig QUIET)

# verve_require_config(<Package> <debian-package> [find_package args...])
macro(verve_require_config package debian_package)
  find_package(${package} ${ARGN} CONFIG QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR "verve-assets needs ${package}: install the Debian package '${debian_package}' "
                        "(apt-get install ${debian_package}, or run scripts/setup)")
  endif()
endmacro()

# verve_require_pkgconfig(<prefix> <pkg-config module> <debian-package>): defines PkgConfig::<prefix>.
macro(verve_require_pkgconfig prefix module debian_package)
  if(NOT PKG_CONFIG_FOUND)
    message(FATAL_ERROR "verve-assets needs pkg-config: install the Debian package 'pkg-config'")
  endif()
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET GLOBAL ${module})
  if(NOT ${prefix}_FOUND)
    message(FATAL_ERROR "verve-assets needs ${module}: install the Debian package '${debian_package}' "
                        "(apt-get install ${debian_package}, or run scripts/setup)")
  endif()
endmacro()

# What formats/ and vinspect need.
verve_require_pkgconfig(xxhash libxxhash libxxhash-dev)   # no CMake config in Debian 12
verve_require_pkgconfig(webp libwebp libwebp-dev)          # vmesh WebP texture levels (encode and decode)
verve_require_pkgconfig(png libpng libpng-dev)             # vmesh PNG texture levels (encode and decode)
# Debian's ImathTargets.cmake also names the Python bindings (not installed): CMake warns that
# Imath::PyImath_Python3_11 references a missing file. Harmless: we link only Imath::Imath.
verve_require_config(Imath libimath-dev 3)                # half floats (RGBA16F, half LTC tables)
verve_require_config(nlohmann_json nlohmann-json3-dev 3)  # JSON output of vinspect and reports
verve_require_config(CLI11 libcli11-dev)                  # command lines
if(VERVE_BUILD_TESTS)
  verve_require_config(Catch2 catch2 2)                   # v2 in Debian 12: catch2/catch.hpp
endif()
