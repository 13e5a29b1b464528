# Tests of dtr-replay: the replay clock and configuration, the regression runner (with a
# stand-in core and with the coach's), the golden lesson, and live processes on loopback.
set(DTR_REPLAY_TEST_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/record
    ${PROJECT_SOURCE_DIR}/tests/dds)

# A scripted lesson on DDS, the controller's part (not a test).
add_executable(dtr_test_lesson lesson_publisher_main.cpp)
_dtr_common_flags(dtr_test_lesson)
target_link_libraries(dtr_test_lesson PRIVATE dtr::dds CLI11::CLI11)
set_target_properties(dtr_test_lesson PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Copies chosen topics of a recording into a small file (the golden recordings; not a test).
add_executable(dtr_test_mcap_cut mcap_cut_main.cpp)
_dtr_common_flags(dtr_test_mcap_cut)
target_link_libraries(dtr_test_mcap_cut PRIVATE dtr::mcap dtr::record_core CLI11::CLI11)
set_target_properties(dtr_test_mcap_cut PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

dtr_add_test(replay_core SOURCES replay_core_test.cpp DEPS dtr::replay_core dtr::testing
  LABELS tools TIMEOUT 60)
target_include_directories(test_replay_core PRIVATE ${DTR_REPLAY_TEST_INCLUDES})

# TIMEOUT: the golden simulated lesson through the admittance core takes ~0.2 s per run in a
# release build and ~35 s under ASan + UBSan (Debug): about 250 s for the whole test there.
dtr_add_test(replay_process SOURCES replay_process_test.cpp DEPS dtr::mcap dtr::dds_tools
  LABELS tools TIMEOUT 900)
target_include_directories(test_replay_process PRIVATE ${DTR_REPLAY_TEST_INCLUDES})
add_dependencies(test_replay_process dtr-replay dtr-record dtr-monitor dtr_test_publisher dtr_test_lesson
                 dtr_test_mcap_cut)
if(TARGET dtr-coach)
  add_dependencies(test_replay_process dtr-coach)
endif()

# A live lesson recorded on a loaded machine (two CPU hogs started by the test) replays
# exactly: ~40 s (a 2-figure lesson, every component a process, and its replay).
dtr_add_test(replay_loaded SOURCES replay_loaded_test.cpp DEPS dtr::mcap dtr::dds_tools
  LABELS tools TIMEOUT 300)
target_include_directories(test_replay_loaded PRIVATE ${DTR_REPLAY_TEST_INCLUDES})
foreach(exe dtr-launch dtr-sim dtr-ft-sensor dtr-joint-servo dtr-leg-tracker dtr-admittance dtr-coach dtr-face
        dtr-record dtr-replay dtr-figure-db)
  if(TARGET ${exe})
    add_dependencies(test_replay_loaded ${exe})
  endif()
endforeach()
