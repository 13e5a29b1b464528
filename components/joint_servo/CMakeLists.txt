# Joint servo: the CANopen CiA 402 master of the seven drives (issue 7).
# It needs dtr::canopen, and its tests and benchmark dtr::sim_drives: with DTR_ONLY naming
# joint_servo alone, bring them in here.
foreach(dep canopen sim_drives)
  if(DTR_ONLY AND NOT dep IN_LIST DTR_ONLY AND NOT TARGET dtr_${dep})
    add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../${dep} ${CMAKE_BINARY_DIR}/components/${dep})
  endif()
endforeach()
# Core (deterministic, step-driven, allocation-free per cycle): config, boot plan, the boot of
# one drive (BootSequencer), one CiA 402 drive (Cia402Axis), the watchdogs (Supervisor) and the
# master composing them.
dtr_add_library(joint_servo_core
  SOURCES src/joint_servo_config.cpp src/boot_plan.cpp src/boot_sequencer.cpp src/cia402_axis.cpp
          src/supervisor.cpp src/servo_master.cpp src/bus_plan.cpp
  PUBLIC_DEPS dtr::canopen dtr::common)

# The executable: DDS + transports around the core.
dtr_add_executable(joint-servo
  SOURCES src/main.cpp src/joint_servo_node.cpp
  DEPS dtr::joint_servo_core dtr::canopen dtr::dds CLI11::CLI11)
