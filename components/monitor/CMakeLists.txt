# dtr-monitor (DDS diagnostics), on dtr::dds_tools (components/dds_tools).

# The monitor's functional core: rate windows, the health table, the topology report.
dtr_add_library(monitor_core
  SOURCES src/rate_window.cpp src/health_table.cpp src/topology_report.cpp src/monitor_config.cpp
  PUBLIC_DEPS dtr::dds_tools dtr::common)

dtr_add_executable(monitor
  SOURCES src/main.cpp src/monitor_commands.cpp
  DEPS dtr::monitor_core dtr::dds_tools dtr::dds CLI11::CLI11)
