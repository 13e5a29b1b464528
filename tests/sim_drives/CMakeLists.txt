# Tests of components/sim_drives: the emulated CiA 402 drive and its bus.
dtr_add_test(sim_drives SOURCES sim_drive_test.cpp DEPS dtr::sim_drives
  LABELS joint_servo TIMEOUT 60)
