# Tests of components/figure_db: the six figures, minimum-jerk profiles, their limits (with
# the admittance tests' set-up: tests/admittance/test_support.hpp).
dtr_add_test(admittance_figure_db SOURCES figure_db_test.cpp
  DEPS dtr::figure_db dtr::admittance_core dtr::testing LABELS admittance TIMEOUT 120)
target_include_directories(test_admittance_figure_db PRIVATE ${PROJECT_SOURCE_DIR}/tests/admittance)
