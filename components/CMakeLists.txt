# The components, in dependency order: a folder's `if(TARGET ...)` checks see every folder
# listed before it (components/sim last: it builds the emulated devices of sim_ft, sim_drives
# and sim_lrf into dtr-sim and runs the admittance and coach cores in its experiment runner).
# Link dependencies may point forward; only target checks need the order. A new component is
# added here by hand.
set(DTR_COMPONENTS
  common                                  # core utilities, the DDS layer, the robot model
  canopen scip mcap figure_db             # protocol and file libraries (no DDS of their own)
  ft_sensor joint_servo leg_tracker       # the device drivers
  admittance coach face                   # control, teaching, display
  monitor record replay foxglove          # the tools (monitor holds dtr::dds_tools)
  launch                                  # deployment, supervisor, lesson, fault matrix
  sim_ft sim_drives sim_lrf sim)          # the emulated devices and the simulator
foreach(dir IN LISTS DTR_COMPONENTS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    message(FATAL_ERROR "components/CMakeLists.txt lists '${dir}', which has no CMakeLists.txt")
  endif()
  if(DTR_ONLY AND NOT dir STREQUAL "common" AND NOT dir IN_LIST DTR_ONLY)
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()
