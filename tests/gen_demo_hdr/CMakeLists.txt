# Tests of gen_demo_hdr: physics (white furnace, energy), geometry, SH, the pipeline and its
# command line (unit), and the ../shared/corpus/hdr inputs (conformance). Cube sizes are kept
# small so everything runs in seconds; sweeps and timings live in scripts/bench/ibl.
verve_add_catch_test(gen_demo_hdr_unit_tests LABEL unit
  SOURCES cube_test.cpp ggx_test.cpp sh_test.cpp prefilter_test.cpp reference_test.cpp pipeline_test.cpp rgbe_test.cpp exr_test.cpp exr_layout_test.cpp
  LIBS verve::gen_demo_hdr PkgConfig::OpenEXR)

verve_add_catch_test(gen_demo_hdr_corpus_tests LABEL conformance
  SOURCES corpus_test.cpp
  LIBS verve::gen_demo_hdr)
