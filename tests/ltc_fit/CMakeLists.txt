# ltc_fit's tests: the math (unit, no file I/O) and the tool (tables, report, command line).
verve_add_catch_test(ltc_fit_math_test LABEL unit
  SOURCES ggx_test.cpp ltc_test.cpp sphere_form_factor_test.cpp fit_test.cpp table_test.cpp polygon_test.cpp
  LIBS verve::ltc_fit_math)
verve_add_catch_test(ltc_fit_tool_test LABEL unit
  SOURCES tool_test.cpp
  LIBS verve::ltc_fit nlohmann_json::nlohmann_json)
verve_add_catch_test(ltc_fit_golden_test LABEL golden
  SOURCES golden_test.cpp
  LIBS verve::ltc_fit_math nlohmann_json::nlohmann_json)
