# libFuzzer harnesses (docs/fuzzing.md). Built only with -DDTR_FUZZ=ON (preset `fuzz`, clang 14,
# ASan + UBSan): `cmake --build --preset fuzz` builds the target fuzz_all. scripts/fuzz.sh runs
# them; each harness's seed corpus is corpus/<name>/.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DTR_FUZZ needs clang (libFuzzer): use the preset fuzz (clang++-14)")
endif()
add_custom_target(fuzz_all)
set(_c ${PROJECT_SOURCE_DIR}/components)

# dtr_add_fuzzer(NAME SOURCES ... [DEPS ...] [INCLUDE ...]) -> build/fuzz/fuzz/fuzz_NAME
function(dtr_add_fuzzer name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;INCLUDE" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzz.cpp ${A_SOURCES})
  _dtr_common_flags(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${A_INCLUDE})
  target_link_libraries(fuzz_${name} PRIVATE ${A_DEPS})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzz_all fuzz_${name})
endfunction()

dtr_add_fuzzer(rdt DEPS dtr::rdt)
dtr_add_fuzzer(scip DEPS dtr::scip)
dtr_add_fuzzer(python_can DEPS dtr::canopen)
dtr_add_fuzzer(canopen DEPS dtr::canopen)
dtr_add_fuzzer(mcap DEPS dtr::mcap)

# The IDL model and the generic CDR decoder are compiled here from their sources: the rest
# of dtr::dds_tools is the DDS participant, not needed by a parser.
set(_idl_text ${CMAKE_CURRENT_BINARY_DIR}/dtr_idl_text.cpp)
add_custom_command(
  OUTPUT ${_idl_text}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/idl/dtr.idl -DOUT=${_idl_text} -DNAME=dtr_idl_text
          -P ${_c}/dds_tools/cmake/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/dtr.idl ${_c}/dds_tools/cmake/embed_text.cmake
  VERBATIM)
set(_idl_sources ${_c}/dds_tools/src/idl_model.cpp ${_c}/dds_tools/src/cdr_decoder.cpp
                 ${_c}/dds_tools/src/value.cpp)
dtr_add_fuzzer(idl SOURCES ${_idl_sources} INCLUDE ${_c}/dds_tools/include DEPS nlohmann_json::nlohmann_json)
dtr_add_fuzzer(cdr SOURCES ${_idl_sources} ${_idl_text} INCLUDE ${_c}/dds_tools/include
               DEPS dtr::dds nlohmann_json::nlohmann_json)

# The configuration loaders: each component's loader source (not its whole core library).
dtr_add_fuzzer(config
  SOURCES ${_c}/ft_sensor/src/ft_sensor_config.cpp
          ${_c}/joint_servo/src/joint_servo_config.cpp
          ${_c}/coach/src/coach_config.cpp ${_c}/coach/src/names.cpp
          ${_c}/record/src/record_config.cpp
          ${_c}/leg_tracker/src/node_config.cpp ${_c}/leg_tracker/src/leg_tracker_config.cpp
          ${_c}/leg_tracker/src/polygon.cpp
          ${_c}/sim_ft/src/sim_ft_config.cpp
  INCLUDE ${_c}/ft_sensor/include ${_c}/joint_servo/include ${_c}/coach/include
          ${_c}/record/include ${_c}/leg_tracker/include ${_c}/sim_ft/include
          ${_c}/mcap/include
  DEPS dtr::common dtr::rdt dtr::canopen dtr::mcap)
dtr_add_fuzzer(deployment DEPS dtr::launch_core)
