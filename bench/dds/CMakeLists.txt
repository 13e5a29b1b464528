# The cost of DDS Security (not a test: figures; docs/security.md).
add_executable(bench_security security_bench.cpp)
_dtr_common_flags(bench_security)
target_link_libraries(bench_security PRIVATE dtr::dds)
target_compile_definitions(bench_security PRIVATE DTR_CONFIG_DIR="${DTR_CONFIG_DIR}"
  DTR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_security PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
