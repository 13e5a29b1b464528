# bench_e2e: the sensor-to-drive path with the real executables (prints figures; not a ctest
# test). Added by bench/CMakeLists.txt when DTR_BUILD_BENCHMARKS is ON. See
# docs/performance.md.
add_executable(bench_e2e e2e_bench.cpp)
_dtr_common_flags(bench_e2e)
target_link_libraries(bench_e2e PRIVATE dtr::admittance_core dtr::ft_core dtr::joint_servo_core
  dtr::sim_drives dtr::canopen dtr::dds Threads::Threads)
target_compile_definitions(bench_e2e PRIVATE DTR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  DTR_CONFIG_DIR="${DTR_CONFIG_DIR}")
set_target_properties(bench_e2e PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
foreach(_exe IN ITEMS dtr-launch dtr-sim dtr-ft-sensor dtr-joint-servo dtr-leg-tracker dtr-admittance
                      dtr-coach dtr-face dtr-record)
  if(TARGET ${_exe})
    add_dependencies(bench_e2e ${_exe})
  endif()
endforeach()
