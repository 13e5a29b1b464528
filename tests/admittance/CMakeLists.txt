# Tests of components/admittance (tests/figure_db has those of the figure database).
add_library(admittance_test_support STATIC fig7_scenario.cpp)
_dtr_common_flags(admittance_test_support)
target_link_libraries(admittance_test_support PUBLIC dtr::admittance_core)
target_include_directories(admittance_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
dtr_use_test_paths(admittance_test_support)

foreach(name law kinematics motion_generator stop stability fig7 core_alloc
        config torque input_mailbox)
  dtr_add_test(admittance_${name} SOURCES ${name}_test.cpp
    DEPS admittance_test_support dtr::admittance_core dtr::testing LABELS admittance TIMEOUT 120)
endforeach()

# The Fig. 7 scenario as CSV (docs/admittance.md); a tool, not a test.
add_executable(admittance_fig7 fig7_main.cpp)
_dtr_common_flags(admittance_fig7)
dtr_use_test_paths(admittance_fig7)
target_link_libraries(admittance_fig7 PRIVATE admittance_test_support)
set_target_properties(admittance_fig7 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# The executables: command line contracts, offline CSV, the DDS node with test peers.
dtr_add_test(admittance_cli SOURCES cli_test.cpp DEPS admittance_test_support
  LABELS admittance TIMEOUT 120)
add_dependencies(test_admittance_cli dtr-admittance dtr-figure-db)
dtr_add_test(admittance_node SOURCES node_test.cpp DEPS admittance_test_support dtr::dds
  LABELS admittance TIMEOUT 180)
add_dependencies(test_admittance_node dtr-admittance)
