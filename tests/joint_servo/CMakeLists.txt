# Tests of components/joint_servo (the master core, its configuration, the executable).
dtr_add_test(joint_servo_config SOURCES config_test.cpp DEPS dtr::joint_servo_core
  LABELS joint_servo TIMEOUT 60)
dtr_add_test(joint_servo_master SOURCES servo_master_test.cpp
  DEPS dtr::joint_servo_core dtr::sim_drives dtr::testing LABELS joint_servo TIMEOUT 120)
dtr_add_test(joint_servo_cli SOURCES cli_test.cpp DEPS dtr::dds
  LABELS joint_servo TIMEOUT 120)
add_dependencies(test_joint_servo_cli dtr-joint-servo dtr-sim-drives)
dtr_add_test(joint_servo_e2e SOURCES e2e_test.cpp DEPS dtr::dds dtr::canopen
  LABELS joint_servo TIMEOUT 180)
add_dependencies(test_joint_servo_e2e dtr-joint-servo dtr-sim-drives)
dtr_add_test(joint_servo_drive_reactions SOURCES drive_reactions_test.cpp
  DEPS dtr::joint_servo_core dtr::sim_drives dtr::testing LABELS joint_servo TIMEOUT 120)
dtr_add_test(joint_servo_safety_chain SOURCES safety_chain_test.cpp
  DEPS dtr::joint_servo_core dtr::sim_drives dtr::testing LABELS joint_servo TIMEOUT 120)
# The parts of the master, each beside its class: the boot of one drive, one CiA 402 drive,
# the watchdogs.
dtr_add_test(joint_servo_boot_sequencer SOURCES boot_sequencer_test.cpp
  DEPS dtr::joint_servo_core dtr::sim_drives dtr::testing LABELS joint_servo TIMEOUT 60)
dtr_add_test(joint_servo_cia402_axis SOURCES cia402_axis_test.cpp
  DEPS dtr::joint_servo_core dtr::sim_drives dtr::testing LABELS joint_servo TIMEOUT 60)
dtr_add_test(joint_servo_supervisor SOURCES supervisor_test.cpp
  DEPS dtr::joint_servo_core dtr::sim_drives dtr::testing LABELS joint_servo TIMEOUT 60)
