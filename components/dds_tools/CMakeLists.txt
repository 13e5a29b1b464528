# dtr::dds_tools, the library the monitor, the recorder, the replayer and the Foxglove bridge
# share: the IDL model and generic CDR decoding (from the IDL text embedded at build time),
# the type registry of our 12 types, raw payload readers and writers, QoS summaries and the
# tools' participant with discovery.
set(DTR_IDL_SOURCE ${PROJECT_SOURCE_DIR}/idl/dtr.idl)
set(DTR_IDL_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/dtr_idl_text.cpp)
add_custom_command(
  OUTPUT ${DTR_IDL_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DIN=${DTR_IDL_SOURCE} -DOUT=${DTR_IDL_EMBEDDED} -DNAME=dtr_idl_text
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${DTR_IDL_SOURCE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding idl/dtr.idl in dtr::dds_tools"
  VERBATIM)

dtr_add_library(dds_tools
  SOURCES src/value.cpp src/idl_model.cpp src/cdr_decoder.cpp
          src/type_registry.cpp src/raw_pubsub_type.cpp src/qos_summary.cpp
          src/tool_participant.cpp src/value_diff.cpp src/raw_read_loop.cpp src/reader_qos.cpp
          ${DTR_IDL_EMBEDDED}
  PUBLIC_DEPS dtr::dds dtr::idl fastrtps fastcdr
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
