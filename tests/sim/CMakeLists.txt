# Tests of the simulator: the physics core, the device wiring of dtr-sim, the experiment
# runner, and the end-to-end lesson over DDS (label e2e).
dtr_add_test(sim_core
  SOURCES drive_axis_test.cpp coupled_dynamics_test.cpp partner_test.cpp gait_test.cpp
          scenario_test.cpp world_test.cpp student_store_test.cpp statistics_test.cpp
  DEPS dtr::sim_core dtr::testing
  LABELS sim unit
  TIMEOUT 120)

# The device wiring of dtr-sim and the process tests (every component is defined before
# tests/ is read).
set(_st ${PROJECT_SOURCE_DIR}/tests/sim)
if(TARGET dtr::sim_devices)
  set(_wiring_deps dtr::sim_devices dtr::sim_core)
  if(TARGET dtr::canopen)
    list(APPEND _wiring_deps dtr::canopen)
    dtr_add_test(sim_device_wiring SOURCES ${_st}/device_wiring_test.cpp
      DEPS ${_wiring_deps} LABELS sim TIMEOUT 120)
  endif()
endif()

# The whole system over DDS for one short lesson (~1 min). It needs every executable; a
# missing one makes it skip with a message naming it.
dtr_add_test(sim_e2e SOURCES ${_st}/e2e_lesson_test.cpp DEPS dtr::dds LABELS e2e TIMEOUT 180)
# Real-time processes with 5-50 ms deadlines: nothing else runs beside it.
set_tests_properties(sim_e2e PROPERTIES RUN_SERIAL TRUE)
foreach(_exe IN ITEMS dtr-launch dtr-sim dtr-ft-sensor dtr-joint-servo dtr-leg-tracker dtr-admittance
                      dtr-coach dtr-face dtr-record)
  if(TARGET ${_exe})
    add_dependencies(test_sim_e2e ${_exe})
  endif()
endforeach()

# The study runner: one thread and several give the same results (runs dtr-sim).
dtr_add_test(sim_experiment_threads SOURCES ${_st}/experiment_threads_test.cpp DEPS dtr::dds
  LABELS sim TIMEOUT 300)
if(TARGET dtr-sim)
  add_dependencies(test_sim_experiment_threads dtr-sim)
endif()
