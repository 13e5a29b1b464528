# tests/NAME/ holds the tests of components/NAME, one folder per component and in the order
# of components/CMakeLists.txt (the list is read from there: a component without its tests
# folder is a configuration error). Two folders are not a component's:
#   support  the test support library (allocation counter, JSON reader), first;
#   fuzz     the libFuzzer harnesses, a build of their own (preset fuzz, added by the
#            top-level CMakeLists.txt with DTR_FUZZ; docs/fuzzing.md, scripts/fuzz.sh).
# Suites that run several executables live with the component whose contract they check:
# DDS Security, Cyclone DDS interoperability and --version of every executable in tests/dds.
# Every test finds the shared helpers (dtr/testing/test_domain.hpp: a DDS domain of its own).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support/include)
get_property(DTR_COMPONENTS GLOBAL PROPERTY DTR_COMPONENTS)
set(DTR_TEST_DIRS support ${DTR_COMPONENTS})
file(GLOB _test_folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _test_folders)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND NOT dir IN_LIST DTR_TEST_DIRS
     AND NOT dir STREQUAL "fuzz")
    message(FATAL_ERROR "tests/${dir} is not the tests folder of a component of "
      "components/CMakeLists.txt (nor support or fuzz)")
  endif()
endforeach()
foreach(dir IN LISTS DTR_TEST_DIRS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    message(FATAL_ERROR "tests/${dir}/CMakeLists.txt is missing: every component of "
      "components/CMakeLists.txt has its tests folder")
  endif()
  if(DTR_ONLY AND NOT dir STREQUAL "support" AND NOT dir IN_LIST DTR_ONLY)
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()
