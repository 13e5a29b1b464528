# Tests of components/dds_tools (dtr::dds_tools): the IDL model, CDR decoding, the type
# registry (typed samples from tests/record and tests/dds).
dtr_add_test(monitor_idl_cdr SOURCES idl_cdr_test.cpp DEPS dtr::dds_tools dtr::testing_json
  LABELS tools TIMEOUT 60)
target_include_directories(test_monitor_idl_cdr PRIVATE ${PROJECT_SOURCE_DIR}/tests/record
  ${PROJECT_SOURCE_DIR}/tests/dds)
