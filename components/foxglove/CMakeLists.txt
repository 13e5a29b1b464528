# dtr-foxglove: the live bridge to Foxglove (Foxglove WebSocket protocol on Boost.Beast),
# and dtr::foxglove_scene, the Foxglove schemas of the 3D picture (shared with dtr-record).
find_package(Boost 1.74 REQUIRED)

dtr_add_library(foxglove_scene
  SOURCES src/schemas.cpp src/scene.cpp
  PUBLIC_DEPS dtr::common dtr::dds_tools)

dtr_add_library(foxglove_ws
  SOURCES src/protocol.cpp src/ws_server.cpp
  PUBLIC_DEPS Boost::headers Threads::Threads spdlog::spdlog
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

dtr_add_executable(foxglove
  SOURCES src/main.cpp
  DEPS dtr::foxglove_ws dtr::foxglove_scene dtr::dds_tools dtr::dds CLI11::CLI11)
