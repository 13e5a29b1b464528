# dtr-replay: MCAP -> DDS, and the regression mode that feeds recorded lessons through the
# cores. The core library (clock, configuration, regression runner, core adapters) has no
# DDS and no clock.
set(DTR_REPLAY_CORES src/coach_regression_core.cpp src/admittance_regression_core.cpp)
dtr_add_library(replay_core
  SOURCES src/replay_config.cpp src/regression_runner.cpp ${DTR_REPLAY_CORES}
  PUBLIC_DEPS dtr::mcap dtr::dds_tools dtr::coach_node dtr::admittance_core dtr::common)

dtr_add_executable(replay
  SOURCES src/main.cpp
  DEPS dtr::replay_core dtr::record_core dtr::dds_tools dtr::dds CLI11::CLI11)
