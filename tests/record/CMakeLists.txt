# Tests of dtr::record_core and dtr-record, and the helpers the mcap, monitor and replay
# tests share (test publisher, process helpers).
set(DTR_TOOLS_TEST_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/dds)

# Publishes the deterministic samples of tests/dds/dds_samples.hpp (not a test).
add_executable(dtr_test_publisher test_publisher_main.cpp)
_dtr_common_flags(dtr_test_publisher)
target_include_directories(dtr_test_publisher PRIVATE ${DTR_TOOLS_TEST_INCLUDES})
target_link_libraries(dtr_test_publisher PRIVATE dtr::dds CLI11::CLI11)
set_target_properties(dtr_test_publisher PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

function(dtr_tools_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;DEPS;NEEDS" ${ARGN})
  dtr_add_test(${name} SOURCES ${A_SOURCES} DEPS ${A_DEPS} LABELS tools TIMEOUT ${A_TIMEOUT})
  target_include_directories(test_${name} PRIVATE ${DTR_TOOLS_TEST_INCLUDES})
  if(A_NEEDS)
    add_dependencies(test_${name} ${A_NEEDS})
  endif()
endfunction()

dtr_tools_test(record_core SOURCES record_core_test.cpp DEPS dtr::record_core TIMEOUT 60)
dtr_tools_test(mcap_foxglove SOURCES mcap_foxglove_test.cpp DEPS dtr::record_core dtr::dds_tools dtr::testing_json TIMEOUT 300)
dtr_tools_test(record_process SOURCES record_process_test.cpp DEPS dtr::mcap dtr::dds_tools dtr::testing_json
  NEEDS dtr-record dtr-replay dtr_test_publisher TIMEOUT 300)
