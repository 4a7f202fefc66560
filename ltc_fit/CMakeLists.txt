# ltc_fit: fits the GGX LTC tables (ltc.bin). Two libraries and a thin main:
#   verve::ltc_fit_math  the math (GGX, LTC, lobe error, the per-cell and per-table fits), no I/O
#   verve::ltc_fit       tables to verve::ltc::Tables, the report, the tool's run() behind main
verve_require_config(NLopt libnlopt-cxx-dev)   # the optimiser (its C API)
verve_require_config(TBB libtbb-dev)           # parallel cells
if(TARGET NLopt::nlopt)
  set(VERVE_NLOPT_TARGET NLopt::nlopt)
else()
  set(VERVE_NLOPT_TARGET NLopt::nlopt_cxx)
endif()

verve_add_library(ltc_fit_math ltc_fit_math
  SOURCES src/ggx.cpp src/ltc.cpp src/lobe_error.cpp src/fit.cpp src/fit_table.cpp
          src/sphere_form_factor.cpp src/cell_stats.cpp
  PUBLIC_LIBS verve::common  # vec3.h, sequence.h
  PRIVATE_LIBS ${VERVE_NLOPT_TARGET} TBB::tbb)

verve_add_library(ltc_fit_lib ltc_fit
  SOURCES src/tables.cpp src/report.cpp src/tool.cpp
  PUBLIC_LIBS verve::ltc_fit_math verve::formats
  PRIVATE_LIBS nlohmann_json::nlohmann_json CLI11::CLI11)
verve_add_tool(ltc_fit SOURCES src/main.cpp LIBS verve::ltc_fit)
