# Benchmark of the inbox (prints figures; not a test).
add_executable(bench_coach_journal bench_coach_journal.cpp)
_dtr_common_flags(bench_coach_journal)
target_link_libraries(bench_coach_journal PRIVATE dtr::coach_node)
set_target_properties(bench_coach_journal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
