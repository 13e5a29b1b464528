# tests/NAME/ holds the tests of components/NAME (and the cross-component suites below), in
# the order of components/CMakeLists.txt; the support library first, version last (it
# reads the list of every executable). tests/fuzz is the fuzz preset's (top level).
# Every test finds the shared helpers (dtr/testing/test_domain.hpp: a DDS domain of its own).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support/include)
set(DTR_TEST_DIRS
  support
  common canopen scip ft_sensor joint_servo leg_tracker
  admittance coach face
  monitor record replay foxglove
  launch sim
  interop security                        # across components: Cyclone DDS interop, DDS Security
  version)
foreach(dir IN LISTS DTR_TEST_DIRS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    message(FATAL_ERROR "tests/CMakeLists.txt lists '${dir}', which has no CMakeLists.txt")
  endif()
  if(DTR_ONLY AND NOT dir STREQUAL "support" AND NOT dir IN_LIST DTR_ONLY)
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()
