# Tests of components/mcap (dtr::mcap): the writer and reader round trip, CRC32, recovery of
# damaged files; tests/record/tool_test_support.hpp has the process and folder helpers.
foreach(name mcap_roundtrip mcap_recovery)
  dtr_add_test(${name} SOURCES ${name}_test.cpp DEPS dtr::mcap LABELS tools)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/record)
endforeach()
set_tests_properties(mcap_roundtrip PROPERTIES TIMEOUT 60)
set_tests_properties(mcap_recovery PROPERTIES TIMEOUT 120)
