# common/'s own tests: the shared math against brute-force references, the error plumbing's
# printed form, the module search's refusal. Quick and self-contained (label unit).
verve_add_catch_test(common_unit_tests LABEL unit
  SOURCES math_test.cpp errors_test.cpp
  LIBS verve::common CLI11::CLI11)
