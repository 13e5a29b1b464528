# F/T sensor reader (ATI Net F/T over RDT): the wire codec, the deterministic processing core,
# the socket/DDS shell and the dtr-ft-sensor executable. docs/ft_sensor.md.

# RDT wire formats, units and sequence tracking: pure functions, no sockets.
dtr_add_library(rdt
  SOURCES src/rdt_protocol.cpp)

# Processing core: bias, low-pass, gravity compensation, frame transform, fault checks.
# Never reads a clock, a socket or DDS; no allocation after construction.
dtr_add_library(ft_core
  SOURCES src/wrench.cpp src/biquad.cpp src/low_pass_filter.cpp src/gravity_compensator.cpp
          src/wrench_transform.cpp src/latency_histogram.cpp src/ft_sensor_config.cpp
          src/ft_core.cpp
  PUBLIC_DEPS dtr::rdt dtr::common)

# Device I/O: the RDT UDP client and the READCALINFO TCP client.
dtr_add_library(ft_io
  SOURCES src/rdt_client.cpp src/calibration_client.cpp
  PUBLIC_DEPS dtr::rdt)

dtr_add_executable(ft-sensor
  SOURCES src/main.cpp src/ft_sensor_node.cpp
  DEPS dtr::ft_core dtr::ft_io dtr::common CLI11::CLI11)

# Benchmarks (not tests): latency arrival -> published against a bare UDP loop, CPU use.
if(DTR_BUILD_BENCHMARKS)
  add_executable(bench_ft_sensor ${PROJECT_SOURCE_DIR}/bench/ft_sensor/ft_sensor_bench.cpp)
  _dtr_common_flags(bench_ft_sensor)
  target_link_libraries(bench_ft_sensor PRIVATE dtr::sim_ft dtr::ft_core dtr::ft_io dtr::common)
  target_compile_definitions(bench_ft_sensor PRIVATE DTR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    DTR_CONFIG_DIR="${DTR_CONFIG_DIR}")
  set_target_properties(bench_ft_sensor PROPERTIES RUNTIME_OUTPUT_DIRECTORY
    ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(bench_ft_sensor dtr-ft-sensor)
endif()

# The filter runs at every sample (and every step of the fast experiment runner, issue 19):
# -O3, no fast-math (the same results).
set_source_files_properties(src/low_pass_filter.cpp src/biquad.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
