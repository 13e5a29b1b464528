# Emulated CiA 402 drives (library for tests and the simulator, and dtr-sim-drives).
dtr_add_library(sim_drives
  SOURCES src/sim_drive.cpp src/sim_drive_bus.cpp src/sim_drive_config.cpp
  PUBLIC_DEPS dtr::canopen dtr::common)

dtr_add_executable(sim-drives
  SOURCES src/main.cpp
  DEPS dtr::sim_drives dtr::canopen dtr::dds CLI11::CLI11)
