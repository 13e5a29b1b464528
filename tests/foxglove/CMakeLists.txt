# Tests of dtr-foxglove and the Foxglove schema channels (dtr::foxglove_scene, also in
# the recorder's MCAP). The process tests use Foxglove's own client library and decoder
# (Node.js, tests/foxglove/package.json; node_modules installed by `npm ci` on first use).
set(DTR_FOXGLOVE_TEST_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/record
    ${PROJECT_SOURCE_DIR}/tests/dds)

dtr_add_test(foxglove_protocol SOURCES protocol_test.cpp
  DEPS dtr::foxglove_ws nlohmann_json::nlohmann_json LABELS tools TIMEOUT 60)
dtr_add_test(foxglove_scene SOURCES scene_test.cpp
  DEPS dtr::foxglove_scene LABELS tools TIMEOUT 60)
target_include_directories(test_foxglove_scene PRIVATE ${DTR_FOXGLOVE_TEST_INCLUDES})

dtr_add_test(foxglove_bridge SOURCES bridge_test.cpp
  DEPS dtr::dds nlohmann_json::nlohmann_json LABELS tools TIMEOUT 300)
target_include_directories(test_foxglove_bridge PRIVATE ${DTR_FOXGLOVE_TEST_INCLUDES})
add_dependencies(test_foxglove_bridge dtr-foxglove dtr-record dtr_test_publisher)
