verve_add_library(verve_inspect inspect
  SOURCES inspect.cpp vmesh_json.cpp venv_json.cpp ltc_json.cpp texture_dump.cpp
  PUBLIC_LIBS verve::formats nlohmann_json::nlohmann_json)

verve_add_tool(vinspect SOURCES main.cpp LIBS verve::inspect CLI11::CLI11)
