# Test support: the allocation counter (replaces global operator new for the test binary).
dtr_add_library(testing SOURCES malloc_counter.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# JSON read back with nlohmann::json into a tools::Value (dtr/testing/json_value.hpp, header
# only, without the allocation counter); the test links dtr::dds_tools for tools::Value.
add_library(dtr_testing_json INTERFACE)
add_library(dtr::testing_json ALIAS dtr_testing_json)
target_include_directories(dtr_testing_json INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtr_testing_json INTERFACE nlohmann_json::nlohmann_json)
