# Emulated ATI Net F/T: a real RDT UDP server and READCALINFO TCP server with fault
# injection, as a library (reused by the simulator) and the small dtr-sim-ft executable.
dtr_add_library(sim_ft
  SOURCES src/sim_ft_config.cpp src/sim_ft_server.cpp
  PUBLIC_DEPS dtr::rdt dtr::common Threads::Threads)

dtr_add_executable(sim-ft
  SOURCES src/main.cpp
  DEPS dtr::sim_ft dtr::dds CLI11::CLI11)
