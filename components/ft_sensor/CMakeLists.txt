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
  DEPS dtr::ft_core dtr::ft_io dtr::dds CLI11::CLI11)

# The filter runs at every sample (and every step of the fast experiment runner, issue 19):
# -O3, no fast-math (the same results).
set_source_files_properties(src/low_pass_filter.cpp src/biquad.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
