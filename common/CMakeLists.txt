# common/: what every part shares and none owns: Expected, the diagnostic type and its one printing
# path, the exit-code table, the command-line rules, the dlopen module search, the tools' heap policy (process_memory.h), small vector math
# and quasi-random sequences. It depends on nothing of ours; formats/ and every tool link it.
verve_add_library(verve_common common
  SOURCES
    src/diagnostics.cpp
    src/module_loader.cpp
    src/process_memory.cpp
  PRIVATE_LIBS ${CMAKE_DL_LIBS})
