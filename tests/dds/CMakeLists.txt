# Attacks on the DDS Security of the robot (docs/security.md): each test in its own domain,
# against scripts/make-pki.sh's PKI, the real dtr-joint-servo (with dtr-sim-drives) and
# dtr-admittance. ctest -L security.
dtr_add_test(security_attacks SOURCES attack_test.cpp
  DEPS dtr::common dtr::dds_tools LABELS security TIMEOUT 180)
target_include_directories(test_security_attacks PRIVATE ${PROJECT_SOURCE_DIR}/tests/joint_servo)
add_dependencies(test_security_attacks dtr-joint-servo dtr-sim-drives dtr-admittance dtr-monitor)
# Every executable takes its identity from --security; the permissions grant what the code
# writes (derived from the code's writers and the topic table); the governance's encryption.
dtr_add_test(security_identities SOURCES identity_test.cpp
  DEPS dtr::common LABELS security TIMEOUT 240)
add_dependencies(test_security_identities dtr-coach dtr-admittance dtr-face dtr-ft-sensor
  dtr-joint-servo dtr-leg-tracker dtr-sim dtr-record dtr-replay dtr-foxglove dtr-monitor dtr-launch)
# A short secured lesson (2 figures, ~35 s): the coach scores every figure.
add_test(NAME security_lesson
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_lesson_test.sh $<TARGET_FILE:dtr-launch>
          ${CMAKE_BINARY_DIR}/security_lesson)
set_tests_properties(security_lesson PROPERTIES LABELS "security;lesson" TIMEOUT 150 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
