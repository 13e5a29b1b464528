# The simulator: the physics core (dtr::sim_core, no clock/socket/DDS), the executable dtr-sim
# (real time, emulated devices in-process, ground truth on DDS) and the fast experiment
# runner (dtr-sim experiment: sim + admittance core + coach core in one process).
dtr_add_library(sim_core
  SOURCES src/figure_id.cpp src/physics_config.cpp src/student_profile.cpp src/scenario.cpp
          src/coupled_dynamics.cpp src/partner.cpp src/gait.cpp src/world.cpp
          src/student_store.cpp src/statistics.cpp
  PUBLIC_DEPS dtr::common Eigen3::Eigen)
# The physics' hot path (the fast experiment runner, issue 19): -O3, no fast-math.
set_source_files_properties(src/coupled_dynamics.cpp src/world.cpp src/partner.cpp src/gait.cpp
                            PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")

# The executable needs the emulated devices and, for the experiment runner, the admittance
# and coach cores: components/CMakeLists.txt lists this folder after theirs.
include(${CMAKE_CURRENT_SOURCE_DIR}/executable.cmake)
