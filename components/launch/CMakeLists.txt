# The launcher: a deployment model (YAML), the process supervisor, and dtr-launch with its
# `lesson` mode (the simulated lesson of the README: deploy/sim-lesson.yaml, progress line,
# run folder with the report) and its `faults` mode (the fault matrix, docs/fault-matrix.md:
# reads the student's database (SQLite) and the recording (dtr::mcap)).
dtr_add_library(launch_core
  SOURCES src/deployment.cpp src/line_splitter.cpp src/supervisor.cpp src/systemd_units.cpp
          src/network_profiles.cpp src/run_command.cpp
  PUBLIC_DEPS dtr::common)

find_package(SQLite3 REQUIRED)
dtr_add_executable(launch
  SOURCES src/main.cpp src/lesson.cpp src/lesson_observer.cpp src/faults.cpp src/pki.cpp src/netns_boards.cpp
  DEPS dtr::launch_core dtr::dds dtr::mcap CLI11::CLI11 SQLite::SQLite3 nlohmann_json::nlohmann_json)
# dtr/tools/sample_header.hpp (header only): the SampleHeader of a recorded CDR payload.
target_include_directories(dtr-launch PRIVATE ${PROJECT_SOURCE_DIR}/components/dds_tools/include)
target_compile_definitions(dtr-launch PRIVATE DTR_LAUNCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The robot's systemd units, derived from deploy/robot.yaml (never hand-edited), for the
# package: one service per process, one target per board (docs/deploy.md).
set(_units_dir ${CMAKE_BINARY_DIR}/systemd)
add_custom_command(OUTPUT ${_units_dir}/dtr-control.target
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_units_dir}
  COMMAND dtr-launch ${PROJECT_SOURCE_DIR}/deploy/robot.yaml --systemd-units ${_units_dir} >/dev/null
  DEPENDS dtr-launch ${PROJECT_SOURCE_DIR}/deploy/robot.yaml
  COMMENT "systemd units from deploy/robot.yaml")
add_custom_target(dtr_systemd_units ALL DEPENDS ${_units_dir}/dtr-control.target)
install(DIRECTORY ${_units_dir}/ DESTINATION lib/systemd/system COMPONENT runtime)
# Each board's QoS profile, derived from the boards' addresses in deploy/robot.yaml.
set(_qos_dir ${CMAKE_BINARY_DIR}/qos)
add_custom_command(OUTPUT ${_qos_dir}/robot-control.xml
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_qos_dir}
  COMMAND dtr-launch ${PROJECT_SOURCE_DIR}/deploy/robot.yaml --network-profiles ${_qos_dir}
          --qos-template ${PROJECT_SOURCE_DIR}/config/qos/robot.xml >/dev/null
  DEPENDS dtr-launch ${PROJECT_SOURCE_DIR}/deploy/robot.yaml ${PROJECT_SOURCE_DIR}/config/qos/robot.xml
  COMMENT "per-board QoS profiles from deploy/robot.yaml")
add_custom_target(dtr_network_profiles ALL DEPENDS ${_qos_dir}/robot-control.xml)
install(DIRECTORY ${_qos_dir}/ DESTINATION /etc/dtr/qos COMPONENT runtime)
