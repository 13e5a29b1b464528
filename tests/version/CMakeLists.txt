# --version on every executable (dtr_add_executable registers them): exit 0 and
# "dtr-NAME <project version>" on stdout. tests/CMakeLists.txt reads this folder after every
# component, so the list of executables is complete.
function(dtr_version_tests)
  set(script ${PROJECT_SOURCE_DIR}/tests/version/check_version.sh)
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
