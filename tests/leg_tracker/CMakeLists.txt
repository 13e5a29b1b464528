# Tests of components/leg_tracker (core, driver, executable), with the emulated sensor of
# components/sim_lrf.
set(_unit geometry leg_detector leg_tracker timestamp_mapper config leg_association base_odometry
  fixed_lag_publisher scan_pairing urdf_mount)
# TIMEOUT 600: leg_tracker_leg_tracker takes a few seconds, but ~170 s under ASan + UBSan
# (Debug) next to another test on 2 cores.
foreach(name IN LISTS _unit)
  dtr_add_test(leg_tracker_${name} SOURCES ${name}_test.cpp
    DEPS dtr::leg_tracker_core dtr::sim_lrf dtr::testing LABELS leg_tracker TIMEOUT 600)
endforeach()
dtr_add_test(leg_tracker_scip_client SOURCES scip_client_test.cpp
  DEPS dtr::leg_tracker_driver dtr::sim_lrf LABELS leg_tracker TIMEOUT 120)
# End to end: two dtr-sim-lrf and dtr-leg-tracker as processes, a DDS reader in the test.
dtr_add_test(leg_tracker_e2e SOURCES leg_tracker_e2e_test.cpp
  DEPS dtr::sim_lrf dtr::dds LABELS leg_tracker TIMEOUT 180)
add_dependencies(test_leg_tracker_e2e dtr-leg-tracker dtr-sim-lrf)
