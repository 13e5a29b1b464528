# Tests of components/coach.
find_package(SQLite3 REQUIRED)
dtr_add_test(coach_core SOURCES coach_core_test.cpp DEPS dtr::coach_core dtr::testing
  LABELS coach TIMEOUT 60)
dtr_add_test(coach_property SOURCES coach_property_test.cpp DEPS dtr::coach_core
  LABELS coach TIMEOUT 60)
dtr_add_test(coach_config SOURCES coach_config_test.cpp DEPS dtr::coach_core
  LABELS coach TIMEOUT 60)
dtr_add_test(coach_store SOURCES coach_store_test.cpp DEPS dtr::coach_store SQLite::SQLite3
  LABELS coach TIMEOUT 60)

# The crash test kills this helper repeatedly (not a test itself, so no dtr_add_test).
add_executable(coach_store_writer store_writer_main.cpp)
_dtr_common_flags(coach_store_writer)
target_link_libraries(coach_store_writer PRIVATE dtr::coach_store)
set_target_properties(coach_store_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${CMAKE_BINARY_DIR}/tests)
dtr_add_test(coach_store_crash SOURCES coach_store_crash_test.cpp DEPS dtr::coach_store
  LABELS coach TIMEOUT 120)
add_dependencies(test_coach_store_crash coach_store_writer)
dtr_add_test(coach_cli SOURCES coach_cli_test.cpp DEPS SQLite::SQLite3 LABELS coach TIMEOUT 120)
add_dependencies(test_coach_cli dtr-coach)
dtr_add_test(coach_node SOURCES coach_node_test.cpp DEPS dtr::coach_node dtr::testing
  LABELS coach TIMEOUT 60)
dtr_add_test(coach_input_order SOURCES coach_input_order_test.cpp DEPS dtr::coach_node
  LABELS coach TIMEOUT 60)
dtr_add_test(coach_run SOURCES coach_run_test.cpp DEPS dtr::coach_store dtr::dds
  LABELS coach dds TIMEOUT 120)
add_dependencies(test_coach_run dtr-coach)
# Issue 15 item 5: `dtr-coach run` killed 0-500 ms after figure ends (>= 20 times), restarted;
# every figure end stored exactly once, as a practice or a loss with its reason.
dtr_add_test(coach_kill SOURCES coach_kill_test.cpp DEPS dtr::coach_store dtr::dds SQLite::SQLite3
  LABELS coach coach_crash dds TIMEOUT 240)
add_dependencies(test_coach_kill dtr-coach)
# Fig. 4(b) and Fig. 5: tools/coach/reproduce.sh (dtr-coach CSV, matplotlib PNG, docs/paper-map.md).
add_test(NAME coach_figures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(coach_figures PROPERTIES LABELS "coach" TIMEOUT 120)
