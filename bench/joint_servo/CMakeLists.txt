# Benchmark of the joint servo (prints figures; not a ctest test). Added by bench/CMakeLists.txt
# when DTR_BUILD_BENCHMARKS is ON.
add_executable(bench_joint_servo joint_servo_bench.cpp)
_dtr_common_flags(bench_joint_servo)
target_link_libraries(bench_joint_servo PRIVATE dtr::joint_servo_core dtr::sim_drives dtr::canopen
  dtr::common Threads::Threads)
target_compile_definitions(bench_joint_servo PRIVATE DTR_BENCH_CONFIG_DIR="${DTR_CONFIG_DIR}")
set_target_properties(bench_joint_servo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
