# Admittance controller: motion generator (eq. 4) with the Waltz figure database, admittance
# law (eq. 1, torque variant eq. 3), URDF kinematics, partner safety, stability guard (core,
# no clock, no DDS, no allocation in step), and the dtr-admittance executable (run, offline).
dtr_add_library(admittance_core
  SOURCES src/admittance_config.cpp src/lesson_plan.cpp src/motion_kinematics.cpp
          src/odometry.cpp src/wrench_mapper.cpp src/admittance_law.cpp
          src/gain_rate_limiter.cpp src/command_limiter.cpp src/motion_generator.cpp
          src/partner_safety.cpp src/stop_ramp.cpp
          src/partner_estimator.cpp src/stability_guard.cpp src/torque_law.cpp
          src/admittance_core.cpp src/offline_trace.cpp src/output_messages.cpp
          src/input_mailbox.cpp src/input_messages.cpp
  PUBLIC_DEPS dtr::figure_db dtr::common Eigen3::Eigen)

dtr_add_executable(admittance
  SOURCES src/main.cpp src/offline_command.cpp src/admittance_node.cpp
  DEPS dtr::admittance_core dtr::dds CLI11::CLI11 spdlog::spdlog)

# The step's hot path (what the fast experiment runner spends its time in, issue 19): -O3
# (no fast-math, so the same IEEE results: the replay goldens are bit for bit).
set_source_files_properties(src/admittance_core.cpp src/wrench_mapper.cpp src/admittance_law.cpp
                            src/command_limiter.cpp src/motion_generator.cpp
                            src/partner_safety.cpp src/odometry.cpp src/motion_kinematics.cpp
                            src/stop_ramp.cpp src/gain_rate_limiter.cpp src/stability_guard.cpp
                            src/partner_estimator.cpp
                            PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
