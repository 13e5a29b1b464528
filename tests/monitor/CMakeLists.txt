# Tests of dtr-monitor (tests/dds_tools has those of dtr::dds_tools).
set(DTR_MONITOR_TEST_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/record
    ${PROJECT_SOURCE_DIR}/tests/dds)
dtr_add_test(monitor_core SOURCES monitor_core_test.cpp DEPS dtr::monitor_core dtr::testing dtr::testing_json LABELS tools TIMEOUT 60)
dtr_add_test(monitor_process SOURCES monitor_process_test.cpp DEPS dtr::dds_tools dtr::testing_json LABELS tools TIMEOUT 300)
target_include_directories(test_monitor_process PRIVATE ${DTR_MONITOR_TEST_INCLUDES})
add_dependencies(test_monitor_process dtr-monitor dtr-record dtr-replay dtr_test_publisher)
