# Benchmark (not a test): one-way latency of a wrench sample, loopback against board to board
# (scripts/netns-latency.sh; figures in docs/deploy.md).
add_executable(bench_wrench_hop wrench_hop_bench.cpp)
_dtr_common_flags(bench_wrench_hop)
target_link_libraries(bench_wrench_hop PRIVATE dtr::dds)
set_target_properties(bench_wrench_hop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
