# Benchmarks of the admittance controller (built when DTR_BUILD_BENCHMARKS is ON; not ctest
# tests). Added by bench/CMakeLists.txt. See docs/admittance.md.
add_executable(bench_admittance step_bench.cpp)
_dtr_common_flags(bench_admittance)
target_link_libraries(bench_admittance PRIVATE dtr::admittance_core dtr::common)
target_compile_definitions(bench_admittance PRIVATE DTR_CONFIG_DIR="${DTR_CONFIG_DIR}")
set_target_properties(bench_admittance PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
