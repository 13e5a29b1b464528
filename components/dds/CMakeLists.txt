# dtr::dds, the DDS layer (Fast DDS): the participant, typed readers and writers, the
# wait-set loop and the write timing (dds.hpp), the topic table (topics.hpp) and the type
# support (message_traits.hpp), DDS Security (security.hpp), the health reporter, and the
# options every executable has (cli.hpp: --config, --domain, --qos, --security, --version).
# The headers keep their dtr/common/ include paths. Cores link dtr::common, never this.
file(GLOB DTR_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
dtr_add_library(dds
  SOURCES ${DTR_DDS_SOURCES}
  PUBLIC_DEPS dtr::common dtr::idl fastrtps fastcdr CLI11::CLI11)
# The project version for --version (cli.cpp only: a new version rebuilds one file).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dtr/common/version.hpp @ONLY)
target_include_directories(dtr_dds PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
