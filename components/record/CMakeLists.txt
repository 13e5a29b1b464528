# dtr-record: DDS -> MCAP. The core (topic filter, loss counter, recording files and
# splitting, configuration) has no DDS and no clock; the executable wires it to DDS.
dtr_add_library(record_core
  SOURCES src/topic_filter.cpp src/loss_counter.cpp src/record_config.cpp src/recording.cpp
  PUBLIC_DEPS dtr::mcap dtr::common)

dtr_add_executable(record
  SOURCES src/main.cpp
  DEPS dtr::record_core dtr::foxglove_scene dtr::dds_tools dtr::dds CLI11::CLI11)
