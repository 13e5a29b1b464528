# One way to make every target of the project.
#   dtr_add_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [INCLUDE dir])
#   dtr_add_executable(NAME SOURCES ... [DEPS ...])     -> binary dtr-NAME
#   dtr_add_test(NAME SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s] [NO_GTEST_MAIN])
include_guard(GLOBAL)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(DTR_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
# DTR_FUZZ (clang only, preset `fuzz`): every target gets libFuzzer's coverage
# instrumentation; the harnesses of tests/fuzz/ link the fuzzer. docs/fuzzing.md.
option(DTR_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang)" OFF)

# `cmake --build ... --target dtr_executables`: every dtr-* executable and nothing else (the
# main job, scripts/lesson.sh, builds only what it runs; the tests build with the test command).
if(NOT TARGET dtr_executables)
  add_custom_target(dtr_executables)
endif()

function(_dtr_common_flags target)
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror
    -Wno-error=deprecated-declarations)
  if(DTR_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${DTR_SANITIZE} -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=${DTR_SANITIZE})
  endif()
  if(DTR_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

function(dtr_add_library name)
  cmake_parse_arguments(A "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;INCLUDE" ${ARGN})
  add_library(dtr_${name} ${A_SOURCES})
  add_library(dtr::${name} ALIAS dtr_${name})
  _dtr_common_flags(dtr_${name})
  if(A_INCLUDE)
    target_include_directories(dtr_${name} PUBLIC ${A_INCLUDE})
  else()
    target_include_directories(dtr_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_link_libraries(dtr_${name} PUBLIC ${A_PUBLIC_DEPS} PRIVATE ${A_PRIVATE_DEPS})
endfunction()

function(dtr_add_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(dtr-${name} ${A_SOURCES})
  _dtr_common_flags(dtr-${name})
  target_link_libraries(dtr-${name} PRIVATE ${A_DEPS})
  set_target_properties(dtr-${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  install(TARGETS dtr-${name} RUNTIME DESTINATION bin)
  add_dependencies(dtr_executables dtr-${name})
  set_property(GLOBAL APPEND PROPERTY DTR_EXECUTABLES dtr-${name})  # tests/dds (version_*)
endfunction()

function(dtr_add_test name)
  cmake_parse_arguments(A "NO_GTEST_MAIN" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(test_${name} ${A_SOURCES})
  _dtr_common_flags(test_${name})
  if(A_NO_GTEST_MAIN)
    target_link_libraries(test_${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock)
  else()
    target_link_libraries(test_${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  endif()
  set_target_properties(test_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  dtr_use_test_paths(test_${name})
  add_test(NAME ${name} COMMAND test_${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

# Tests find the source, config and binary folders at run time (tests/support test_paths.hpp
# reads <build>/dtr_paths.env): no absolute path in the compile commands, so the compiler
# cache is shared between checkouts.
file(WRITE ${CMAKE_BINARY_DIR}/dtr_paths.env
  "DTR_SOURCE_DIR=${PROJECT_SOURCE_DIR}\nDTR_CONFIG_DIR=${DTR_CONFIG_DIR}\n"
  "DTR_BIN_DIR=${CMAKE_BINARY_DIR}/bin\nDTR_TEST_BIN_DIR=${CMAKE_BINARY_DIR}/tests\n")
function(dtr_use_test_paths target)
  target_compile_options(${target} PRIVATE
    -include ${PROJECT_SOURCE_DIR}/tests/support/include/dtr/testing/test_paths.hpp)
  target_compile_definitions(${target} PRIVATE
    "DTR_SOURCE_DIR=::dtr::testing::detail::test_path(\"DTR_SOURCE_DIR\")"
    "DTR_CONFIG_DIR=::dtr::testing::detail::test_path(\"DTR_CONFIG_DIR\")"
    "DTR_BIN_DIR=::dtr::testing::detail::test_path(\"DTR_BIN_DIR\")"
    "DTR_TEST_BIN_DIR=::dtr::testing::detail::test_path(\"DTR_TEST_BIN_DIR\")")
endfunction()

# dtr_check_no_dds(TARGET...): a configuration error when one of these libraries links Fast
# DDS (the target fastrtps or a libfastrtps file), directly or through any dependency; the
# message names the chain. Targets a DTR_ONLY build left out are skipped.
function(_dtr_link_items target out)
  set(items "")
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(l ${target} LINK_LIBRARIES)
    if(l)
      list(APPEND items ${l})
    endif()
  endif()
  get_target_property(il ${target} INTERFACE_LINK_LIBRARIES)
  if(il)
    list(APPEND items ${il})
  endif()
  set(${out} "${items}" PARENT_SCOPE)
endfunction()
function(dtr_check_no_dds)
  foreach(root IN LISTS ARGN)
    if(NOT TARGET ${root})
      continue()
    endif()
    set(queue ${root})
    set(seen ${root})
    set(via_${root} "${root}")
    while(queue)
      list(POP_FRONT queue t)
      _dtr_link_items(${t} items)
      foreach(item IN LISTS items)
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
        if(item MATCHES "^\\$<" OR item STREQUAL "")
          continue()
        endif()
        if(TARGET ${item})
          get_target_property(aliased ${item} ALIASED_TARGET)
          if(aliased)
            set(item ${aliased})
          endif()
        endif()
        if(item STREQUAL "fastrtps" OR item MATCHES "libfastrtps")
          message(FATAL_ERROR "${root} must not link Fast DDS (it is a DDS-free library: "
            "components/CMakeLists.txt), but links it through ${via_${t}} -> ${item}. "
            "Link dtr::common (no DDS) instead of dtr::dds, dtr::idl or dtr::dds_tools.")
        endif()
        if(TARGET ${item} AND NOT item IN_LIST seen)
          list(APPEND seen ${item})
          list(APPEND queue ${item})
          set(via_${item} "${via_${t}} -> ${item}")
        endif()
      endforeach()
    endwhile()
  endforeach()
endfunction()
