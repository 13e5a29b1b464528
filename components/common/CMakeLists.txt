# dtr::common, the core utilities (no DDS): strict YAML configuration, logging, lifecycle and
# signals, periodic loop statistics, the URDF robot model, the stop latch, message
# validation, identities, systemd notification. It links the IDL types (dtr::msg: plain
# structs and their CDR code) but never Fast DDS, so a core that links only dtr::common has
# no DDS (checked by components/CMakeLists.txt). The DDS layer is components/dds (dtr::dds).
find_package(PkgConfig REQUIRED)
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)
file(GLOB DTR_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
dtr_add_library(common
  SOURCES ${DTR_COMMON_SOURCES}
  PUBLIC_DEPS dtr::msg Eigen3::Eigen yaml-cpp spdlog::spdlog Threads::Threads
  PRIVATE_DEPS urdfdom::urdfdom_model PkgConfig::libsystemd)
target_compile_definitions(dtr_common PRIVATE DTR_SOURCE_CONFIG_DIR="${DTR_CONFIG_DIR}")

# The motion-space inertia and the frame transforms run in the controller's step (and in the
# fast experiment runner, issue 19): -O3 (no fast-math, so the same IEEE results).
set_source_files_properties(src/robot_model.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
