# dtr-sim and its device wiring, included by components/sim/CMakeLists.txt once the device
# libraries (components/sim_ft, sim_drives, sim_lrf) and the cores of the experiment runner
# (components/admittance, coach, figure_db, ft_sensor, launch) are defined (the order of
# components/CMakeLists.txt). What a DTR_ONLY build leaves out is left out with a message, and
# dtr-sim says so clearly when asked for it.
set(_sim ${PROJECT_SOURCE_DIR}/components/sim)

set(_sim_dev_deps dtr::sim_core dtr::dds)
set(_sim_dev_defs "")
foreach(_dev IN ITEMS ft drives lrf)
  string(TOUPPER ${_dev} _DEV)
  if(TARGET dtr::sim_${_dev})
    list(APPEND _sim_dev_deps dtr::sim_${_dev})
    list(APPEND _sim_dev_defs DTR_SIM_HAVE_${_DEV}=1)
  else()
    message(STATUS "dtr-sim: components/sim_${_dev} not found: built without that emulated device")
  endif()
endforeach()
if(TARGET dtr::sim_drives AND TARGET dtr::canopen)
  list(APPEND _sim_dev_deps dtr::canopen)
endif()

# The device wiring (a library so that tests/sim can check it in-process).
dtr_add_library(sim_devices
  SOURCES ${_sim}/src/sim_node_config.cpp ${_sim}/src/ft_device.cpp
          ${_sim}/src/drive_devices.cpp ${_sim}/src/lrf_devices.cpp
  PUBLIC_DEPS ${_sim_dev_deps}
  INCLUDE ${_sim}/include)
target_compile_definitions(dtr_sim_devices PRIVATE ${_sim_dev_defs})

set(_sim_exp_sources ${_sim}/src/experiment_unavailable.cpp)
set(_sim_exp_deps "")
if(TARGET dtr::admittance_core AND TARGET dtr::coach_core AND TARGET dtr::figure_db
   AND TARGET dtr::ft_core AND TARGET dtr::launch_core AND EXISTS ${_sim}/src/experiment.cpp)
  set(_sim_exp_sources ${_sim}/src/experiment.cpp ${_sim}/src/experiment_runner.cpp)
  # launch_core: run_command (the plots run without a shell).
  set(_sim_exp_deps dtr::admittance_core dtr::coach_core dtr::figure_db dtr::ft_core
                    dtr::launch_core)
else()
  message(STATUS "dtr-sim: admittance/coach cores not found: `dtr-sim experiment` unavailable")
endif()

dtr_add_executable(sim
  SOURCES ${_sim}/src/main.cpp ${_sim}/src/sim_node.cpp ${_sim_exp_sources}
  DEPS dtr::sim_devices dtr::sim_core dtr::dds ${_sim_exp_deps} CLI11::CLI11)
target_include_directories(dtr-sim PRIVATE ${_sim}/src ${_sim}/include)
target_compile_definitions(dtr-sim PRIVATE DTR_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(EXISTS ${_sim}/src/experiment_runner.cpp)
  set_source_files_properties(${_sim}/src/experiment_runner.cpp TARGET_DIRECTORY dtr-sim
                              PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
endif()
