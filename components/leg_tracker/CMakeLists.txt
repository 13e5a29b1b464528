# Laser leg tracker: the tracker core (deterministic, no clock/socket/DDS, no allocation in
# step), the SCIP 2.0 TCP driver, and the dtr-leg-tracker executable.
dtr_add_library(leg_tracker_core
  SOURCES src/polygon.cpp src/leg_kalman.cpp src/circle_fit.cpp src/scan_projector.cpp
          src/leg_detector.cpp src/leg_smoother.cpp src/leg_association.cpp src/base_odometry.cpp
          src/fixed_lag_publisher.cpp src/leg_tracker.cpp src/leg_tracker_config.cpp
          src/scan_pairing.cpp src/urdf_mount.cpp
          src/node_config.cpp src/timestamp_mapper.cpp
  PUBLIC_DEPS dtr::common Eigen3::Eigen)

# The driver: sockets, but no DDS and no clock of its own (times are passed in).
dtr_add_library(leg_tracker_driver
  SOURCES src/scip_client.cpp
  PUBLIC_DEPS dtr::leg_tracker_core dtr::scip)

dtr_add_executable(leg-tracker
  SOURCES src/main.cpp src/leg_tracker_node.cpp
  DEPS dtr::leg_tracker_driver dtr::leg_tracker_core dtr::dds CLI11::CLI11)
