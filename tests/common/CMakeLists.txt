# Tests of components/common (no DDS): one test binary per *_test.cpp file, linked with
# dtr::common. The DDS layer's tests are in tests/dds.
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS _tests)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_test$" "" name ${stem})
  dtr_add_test(common_${name} SOURCES ${src} DEPS dtr::common dtr::testing LABELS common)
endforeach()

# The build graph (issue 17): the test binaries of the DDS-free libraries (a core, a protocol
# or file library, an emulated device, with dtr::common) load no Fast DDS (ldd), and one
# that links dtr::dds does (so the check can fail). components/CMakeLists.txt checks the
# CMake link graph at configuration; this checks the binaries.
# (Every folder's binaries: not in a DTR_ONLY build.)
if(NOT DTR_ONLY)
  set(_pure_tests common_stop_latch common_robot_model scip_encoding canopen_codec mcap_roundtrip
    admittance_figure_db ft_core joint_servo_config leg_tracker_geometry admittance_law coach_core
    coach_store face_config record_core launch_core sim_core sim_drives ft_sim sim_lrf)
  list(TRANSFORM _pure_tests PREPEND "$<TARGET_FILE:test_" OUTPUT_VARIABLE _pure_files)
  list(TRANSFORM _pure_files APPEND ">")
  add_test(NAME common_no_dds_link
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_dds_link_test.sh ${_pure_files}
            --links-dds $<TARGET_FILE:test_common_dds_exchange>)
  set_tests_properties(common_no_dds_link PROPERTIES TIMEOUT 60 LABELS common)
endif()
