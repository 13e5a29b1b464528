# The emulated Hokuyo UST-10LX: ray casting, a SCIP 2.0 TCP server, a Waltz gait for
# benchmarks (library dtr::sim_lrf, reused by the simulator) and the dtr-sim-lrf executable.
dtr_add_library(sim_lrf
  SOURCES src/sensor_model.cpp src/scan_synthesizer.cpp src/scip_server.cpp src/sim_lrf.cpp
          src/waltz_gait.cpp src/sim_lrf_config.cpp
  PUBLIC_DEPS dtr::scip dtr::common Eigen3::Eigen Threads::Threads)

dtr_add_executable(sim-lrf SOURCES src/main.cpp DEPS dtr::sim_lrf dtr::dds CLI11::CLI11)
