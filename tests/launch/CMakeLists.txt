# Tests of the launcher: the deployment model, the line splitter, and dtr-launch itself as a
# process (starts, prefixes, detects a death, restarts, stops all on SIGINT).
dtr_add_test(launch_core
  SOURCES deployment_test.cpp run_command_test.cpp
  DEPS dtr::launch_core
  LABELS launch unit
  TIMEOUT 60)
dtr_add_test(launch_process
  SOURCES launcher_process_test.cpp
  DEPS dtr::dds
  LABELS launch
  TIMEOUT 120)
add_dependencies(test_launch_process dtr-launch)
dtr_add_test(launch_systemd_units
  SOURCES systemd_units_test.cpp
  DEPS dtr::launch_core
  LABELS launch unit
  TIMEOUT 120)
# The Debian package (cmake/packaging.cmake) built and inspected; needs every executable.
add_test(NAME package_deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(package_deb PROPERTIES TIMEOUT 600 LABELS "launch;package")
dtr_add_test(launch_systemd_notify
  SOURCES systemd_notify_test.cpp
  LABELS launch
  TIMEOUT 60)
if(TARGET dtr-face)
  add_dependencies(test_launch_systemd_notify dtr-face)
endif()
dtr_add_test(launch_network_profiles
  SOURCES network_profiles_test.cpp
  DEPS dtr::launch_core fastrtps  # the profiles are parsed with Fast DDS's XML parser
  LABELS launch unit
  TIMEOUT 60)

# The fault matrix's CI subset (docs/fault-matrix.md): dtr-launch faults with four faults,
# each in its own short lesson (~3 min in all). Real-time processes: nothing else beside it.
add_test(NAME fault_matrix_subset
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix_subset.sh $<TARGET_FILE:dtr-launch>
          ${CMAKE_BINARY_DIR}/fault_matrix_subset)
set_tests_properties(fault_matrix_subset PROPERTIES LABELS "faults" TIMEOUT 400 RUN_SERIAL TRUE)
dtr_add_test(launch_fault_measure
  SOURCES fault_measure_test.cpp
  LABELS launch unit
  TIMEOUT 60)
target_include_directories(test_launch_fault_measure PRIVATE ${PROJECT_SOURCE_DIR}/components/launch/src)
# The deployment across three network namespaces with a cut of the base board's link
# (needs root and every executable of the lesson; skipped with the reason otherwise).
# Real-time processes, and a 5 ms write() budget: nothing else beside it (RUN_SERIAL).
add_test(NAME launch_netns_lesson COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_lesson_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(launch_netns_lesson PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77 LABELS "launch;netns"
  RUN_SERIAL TRUE)
