# The web library (web/): its readers' unit tests under node's test runner (label web) and the
# browser tests in headless Chromium (label browser). Both need node and the npm packages of
# web/package.json (scripts/setup-web installs them into web/node_modules); the browser tests
# need chromium (scripts/debian-packages.txt). A missing tool makes them fail, never skip.
find_program(VERVE_NODE node)
if(NOT VERVE_NODE)
  set(VERVE_NODE node)  # the tests then fail, saying so
endif()
set(web_env
  "VERVE_BIN=${PROJECT_BINARY_DIR}/bin"
  "VERVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "VERVE_CORPUS_DIR=${VERVE_CORPUS_DIR}"
  "VERVE_SHADERS=${PROJECT_BINARY_DIR}/web/shaders.json")

add_test(NAME web_reader_tests
  COMMAND ${VERVE_NODE} --test ${PROJECT_SOURCE_DIR}/web/test/readers.test.mjs
          ${PROJECT_SOURCE_DIR}/web/test/versions.test.mjs
          ${PROJECT_SOURCE_DIR}/web/test/server.test.mjs
          ${PROJECT_SOURCE_DIR}/web/test/stream_parity.test.mjs)
# COST: the longest tests of the run (seconds, roughly), so that a fresh tree's ctest -j starts
# them first instead of leaving them for the end, where one core would idle behind them.
set_tests_properties(web_reader_tests PROPERTIES LABELS web TIMEOUT 300 COST 70
  ENVIRONMENT "${web_env};VERVE_WORK_DIR=${PROJECT_BINARY_DIR}/web_tests/readers")

add_test(NAME web_browser_tests
  COMMAND ${VERVE_NODE} --test ${PROJECT_SOURCE_DIR}/web/test/browser.test.mjs)
# Not RUN_SERIAL: beside other tests SwiftShader's frames get slower, but the run as a whole is
# shorter on CI's 2 cores than with the cores idle while one test rasterises.
set_tests_properties(web_browser_tests PROPERTIES LABELS browser TIMEOUT 600 COST 120
  ENVIRONMENT "${web_env};VERVE_WORK_DIR=${PROJECT_BINARY_DIR}/web_tests/browser")

add_test(NAME web_vpreview_backend_test
  COMMAND ${VERVE_NODE} --test ${PROJECT_SOURCE_DIR}/web/test/vpreview_backend.test.mjs)
set_tests_properties(web_vpreview_backend_test PROPERTIES LABELS browser TIMEOUT 300 COST 40
  ENVIRONMENT "${web_env};VERVE_WORK_DIR=${PROJECT_BINARY_DIR}/web_tests/vpreview")
