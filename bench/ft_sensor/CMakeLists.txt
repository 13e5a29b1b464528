# Benchmarks (not tests): latency arrival -> published against a bare UDP loop, CPU use.
add_executable(bench_ft_sensor ft_sensor_bench.cpp)
_dtr_common_flags(bench_ft_sensor)
target_link_libraries(bench_ft_sensor PRIVATE dtr::sim_ft dtr::ft_core dtr::ft_io dtr::dds)
target_compile_definitions(bench_ft_sensor PRIVATE DTR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  DTR_CONFIG_DIR="${DTR_CONFIG_DIR}")
set_target_properties(bench_ft_sensor PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${CMAKE_BINARY_DIR}/bench)
add_dependencies(bench_ft_sensor dtr-ft-sensor)
