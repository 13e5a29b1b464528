# Tests of components/dds, the DDS layer. The test names keep the prefixes of the folders
# they came from (tests/common, tests/security, tests/interop, tests/version): common_*,
# security_*, interop_*, version_*; their labels too.

# The typed exchange of every topic between two processes (QoS against the topic table) and
# the write timing; the health-counter table on the real HealthReporter; one test binary per
# file, as in tests/common.
foreach(name dds_exchange write_timing health_counters)
  dtr_add_test(common_${name} SOURCES ${name}_test.cpp DEPS dtr::dds dtr::testing LABELS common)
endforeach()

# The echo peer of the two-process DDS test (a separate process on purpose).
add_executable(dds_peer dds_peer.cpp)
_dtr_common_flags(dds_peer)
target_link_libraries(dds_peer PRIVATE dtr::dds)
set_target_properties(dds_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(test_common_dds_exchange dds_peer)
set_tests_properties(common_dds_exchange PROPERTIES TIMEOUT 240)

# Nothing leaves the machine: the exchange in a namespace with a real link, 0 packets out.
add_test(NAME common_loopback_only
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only_test.sh ${CMAKE_BINARY_DIR}/tests)
set_tests_properties(common_loopback_only PROPERTIES TIMEOUT 240 LABELS common
  SKIP_REGULAR_EXPRESSION "^SKIP:")

# The suites below run the robot's executables: a DTR_ONLY build without them leaves them out.
set(_robot_executables dtr-coach dtr-admittance dtr-face dtr-ft-sensor dtr-joint-servo
  dtr-leg-tracker dtr-sim dtr-sim-drives dtr-record dtr-replay dtr-foxglove dtr-monitor dtr-launch)
set(_have_robot TRUE)
foreach(exe IN LISTS _robot_executables)
  if(NOT TARGET ${exe})
    set(_have_robot FALSE)
  endif()
endforeach()
if(_have_robot)
  # Attacks on the DDS Security of the robot (docs/security.md): each test in its own domain,
  # against scripts/make-pki.sh's PKI, the real dtr-joint-servo (with dtr-sim-drives) and
  # dtr-admittance. ctest -L security.
  dtr_add_test(security_attacks SOURCES attack_test.cpp
    DEPS dtr::dds dtr::dds_tools LABELS security TIMEOUT 180)
  target_include_directories(test_security_attacks PRIVATE ${PROJECT_SOURCE_DIR}/tests/joint_servo)
  add_dependencies(test_security_attacks dtr-joint-servo dtr-sim-drives dtr-admittance dtr-monitor)
  # Every executable takes its identity from --security; the permissions grant what the code
  # writes (derived from the code's writers and the topic table); the governance's encryption.
  dtr_add_test(security_identities SOURCES identity_test.cpp
    DEPS dtr::dds LABELS security TIMEOUT 240)
  add_dependencies(test_security_identities dtr-coach dtr-admittance dtr-face dtr-ft-sensor
    dtr-joint-servo dtr-leg-tracker dtr-sim dtr-record dtr-replay dtr-foxglove dtr-monitor dtr-launch)
  # A short secured lesson (2 figures, ~35 s): the coach scores every figure.
  add_test(NAME security_lesson
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_lesson_test.sh $<TARGET_FILE:dtr-launch>
            ${CMAKE_BINARY_DIR}/security_lesson)
  set_tests_properties(security_lesson PROPERTIES LABELS "security;lesson" TIMEOUT 150 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()

# Interoperability: an Eclipse Cyclone DDS reader (C, types from idl/dtr.idl compiled by
# Cyclone's idlc) reads what our Fast DDS writers publish.
find_package(CycloneDDS REQUIRED)
find_program(CYCLONE_IDLC idlc REQUIRED)
set(_cyc_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen)
add_custom_command(
  OUTPUT ${_cyc_gen}/dtr.c ${_cyc_gen}/dtr.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_cyc_gen}
  COMMAND ${CYCLONE_IDLC} -x final -o ${_cyc_gen} ${PROJECT_SOURCE_DIR}/idl/dtr.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/dtr.idl
  COMMENT "Cyclone idlc: C types from idl/dtr.idl"
  VERBATIM)
add_executable(cyclone_reader cyclone_reader.c ${_cyc_gen}/dtr.c)
target_include_directories(cyclone_reader PRIVATE ${_cyc_gen})
target_link_libraries(cyclone_reader PRIVATE CycloneDDS::ddsc)
set_target_properties(cyclone_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
dtr_add_test(interop_cyclone SOURCES cyclone_interop_test.cpp DEPS dtr::dds LABELS interop
  TIMEOUT 120)
target_compile_definitions(test_interop_cyclone PRIVATE
  DTR_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone.xml")
add_dependencies(test_interop_cyclone cyclone_reader)

# --version on every executable (dtr::add_common_options, cli.cpp; dtr_add_executable registers
# them): exit 0 and "dtr-NAME <project version>" on stdout. tests/ is read after every
# component, so the list of executables is complete.
function(dtr_version_tests)
  set(script ${CMAKE_CURRENT_SOURCE_DIR}/check_version.sh)
  get_property(_dtr_executables GLOBAL PROPERTY DTR_EXECUTABLES)
  foreach(exe IN LISTS _dtr_executables)
    add_test(NAME version_${exe} COMMAND ${script} $<TARGET_FILE:${exe}> "${exe} ${PROJECT_VERSION}")
    set_tests_properties(version_${exe} PROPERTIES TIMEOUT 30 LABELS version)
  endforeach()
  if(TARGET dtr-launch)
    add_test(NAME version_dtr-launch_lesson
             COMMAND ${script} $<TARGET_FILE:dtr-launch> "dtr-launch lesson ${PROJECT_VERSION}" lesson)
    set_tests_properties(version_dtr-launch_lesson PROPERTIES TIMEOUT 30 LABELS version)
  endif()
endfunction()
dtr_version_tests()
