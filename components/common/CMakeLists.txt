# The shared library: DDS, configuration, lifecycle, robot model, loop timing, logging.
find_package(PkgConfig REQUIRED)
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)
file(GLOB DTR_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
dtr_add_library(common
  SOURCES ${DTR_COMMON_SOURCES}
  PUBLIC_DEPS dtr::idl fastrtps fastcdr Eigen3::Eigen yaml-cpp spdlog::spdlog CLI11::CLI11
              Threads::Threads
  PRIVATE_DEPS urdfdom::urdfdom_model PkgConfig::libsystemd)
target_compile_definitions(dtr_common PRIVATE DTR_SOURCE_CONFIG_DIR="${DTR_CONFIG_DIR}")
# The project version for --version (cli.cpp only: a new version rebuilds one file).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dtr/common/version.hpp @ONLY)
target_include_directories(dtr_common PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The cost of DDS Security (not a test: figures; docs/security.md).
if(DTR_BUILD_BENCHMARKS)
  add_executable(bench_security ${PROJECT_SOURCE_DIR}/bench/security/security_bench.cpp)
  _dtr_common_flags(bench_security)
  target_link_libraries(bench_security PRIVATE dtr::common)
  target_compile_definitions(bench_security PRIVATE DTR_CONFIG_DIR="${DTR_CONFIG_DIR}"
    DTR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(bench_security PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()

# The motion-space inertia and the frame transforms run in the controller's step (and in the
# fast experiment runner, issue 19): -O3 (no fast-math, so the same IEEE results).
set_source_files_properties(src/robot_model.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
