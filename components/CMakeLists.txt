# The components, in dependency order: a folder's `if(TARGET ...)` checks see every folder
# listed before it (components/sim last: it builds the emulated devices of sim_ft, sim_drives
# and sim_lrf into dtr-sim and runs the admittance and coach cores in its experiment runner).
# Link dependencies may point forward; only target checks need the order. A new component is
# added here by hand, with its tests/<name> folder (tests/CMakeLists.txt reads this list).
set(DTR_COMPONENTS
  common                                  # core utilities, the robot model (no DDS: dtr::common)
  dds                                     # the DDS layer (Fast DDS: dtr::dds)
  canopen scip mcap figure_db             # protocol and file libraries (no DDS)
  dds_tools                               # IDL model, CDR decoding, the tools' participant
  ft_sensor joint_servo leg_tracker       # the device drivers
  admittance coach face                   # control, teaching, display
  monitor record replay foxglove          # the tools
  launch                                  # deployment, supervisor, lesson, fault matrix
  sim_ft sim_drives sim_lrf sim)          # the emulated devices and the simulator
# Built whatever DTR_ONLY says: every other folder needs them.
set(DTR_BASE_COMPONENTS common dds dds_tools)
set_property(GLOBAL PROPERTY DTR_COMPONENTS ${DTR_COMPONENTS})
foreach(dir IN LISTS DTR_COMPONENTS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    message(FATAL_ERROR "components/CMakeLists.txt lists '${dir}', which has no CMakeLists.txt")
  endif()
  if(DTR_ONLY AND NOT dir IN_LIST DTR_BASE_COMPONENTS AND NOT dir IN_LIST DTR_ONLY)
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()

# The libraries without DDS: the cores (deterministic step, no clock, no DDS), the protocol
# and file libraries, the emulated devices and the DDS-free node logic. Each links dtr::common
# and never Fast DDS (fastrtps), directly or through a dependency: the configuration fails
# otherwise, naming the chain (cmake/dtr.cmake dtr_check_no_dds; tests/common checks the
# binaries with ldd).
dtr_check_no_dds(
  dtr::common dtr::msg
  dtr::canopen dtr::scip dtr::mcap dtr::figure_db
  dtr::rdt dtr::ft_core dtr::ft_io
  dtr::joint_servo_core
  dtr::leg_tracker_core dtr::leg_tracker_driver
  dtr::admittance_core
  dtr::coach_core dtr::coach_store
  dtr::face_core
  dtr::record_core dtr::foxglove_ws
  dtr::launch_core
  dtr::sim_core dtr::sim_ft dtr::sim_drives dtr::sim_lrf)
