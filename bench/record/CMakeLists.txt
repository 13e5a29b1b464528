# Benchmarks of dtr-record / dtr-replay (they print figures; not tests). Added by
# bench/CMakeLists.txt.
set(DTR_BENCH_INCLUDES ${PROJECT_SOURCE_DIR}/tests/dds ${PROJECT_SOURCE_DIR}/tests/record
  ${PROJECT_SOURCE_DIR}/tests/support/include)

add_executable(bench_mcap_writer bench_mcap_writer.cpp)
_dtr_common_flags(bench_mcap_writer)
target_include_directories(bench_mcap_writer PRIVATE ${DTR_BENCH_INCLUDES})
target_link_libraries(bench_mcap_writer PRIVATE dtr::record_core dtr::dds_tools)

add_executable(bench_record bench_record.cpp)
_dtr_common_flags(bench_record)
target_include_directories(bench_record PRIVATE ${DTR_BENCH_INCLUDES})
target_link_libraries(bench_record PRIVATE dtr::mcap dtr::dds_tools)
target_compile_definitions(bench_record PRIVATE DTR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  DTR_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests" DTR_CONFIG_DIR="${DTR_CONFIG_DIR}")

add_executable(bench_replay_regression bench_replay_regression.cpp)
_dtr_common_flags(bench_replay_regression)
target_include_directories(bench_replay_regression PRIVATE ${DTR_BENCH_INCLUDES})
target_link_libraries(bench_replay_regression PRIVATE dtr::replay_core dtr::record_core dtr::coach_node)
target_compile_definitions(bench_replay_regression PRIVATE DTR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

foreach(b bench_mcap_writer bench_record bench_replay_regression)
  set_target_properties(${b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
