# IDL -> C++ at build time (never committed), in two libraries:
#   dtr::msg  the types (dtr.h/dtr.cxx: plain structs and their CDR code, Fast CDR only, no
#             Fast DDS): the cores and dtr::common use these;
#   dtr::idl  the DDS type support (dtrPubSubTypes, dtrTypeObject; Fast DDS): the DDS layer.
# fastddsgen runs twice: without -typeobject for the types (so that a constructor does not
# register type objects, which needs Fast DDS), with it for dtrTypeObject.* alone (the tools
# read the types at run time: registerdtrTypes()). The participants register with
# auto_fill_type_information(false) so that other vendors' discovery stays plain (SYSTEM.md
# section 2).
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(DTR_IDL ${CMAKE_CURRENT_SOURCE_DIR}/dtr.idl)
set(DTR_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen/dtr/msg)
set(DTR_IDL_TYPEOBJECT_TMP ${CMAKE_CURRENT_BINARY_DIR}/gen_typeobject)
set(DTR_MSG_FILES ${DTR_IDL_OUT}/dtr.h ${DTR_IDL_OUT}/dtr.cxx)
set(DTR_IDL_FILES
  ${DTR_IDL_OUT}/dtrPubSubTypes.h ${DTR_IDL_OUT}/dtrPubSubTypes.cxx
  ${DTR_IDL_OUT}/dtrTypeObject.h ${DTR_IDL_OUT}/dtrTypeObject.cxx)
add_custom_command(
  OUTPUT ${DTR_MSG_FILES} ${DTR_IDL_FILES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DTR_IDL_OUT} ${DTR_IDL_TYPEOBJECT_TMP}
  COMMAND ${FASTDDSGEN} -replace -d ${DTR_IDL_OUT} ${DTR_IDL}
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${DTR_IDL_TYPEOBJECT_TMP} ${DTR_IDL}
  COMMAND ${CMAKE_COMMAND} -E copy ${DTR_IDL_TYPEOBJECT_TMP}/dtrTypeObject.h
          ${DTR_IDL_TYPEOBJECT_TMP}/dtrTypeObject.cxx ${DTR_IDL_OUT}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${DTR_IDL_TYPEOBJECT_TMP}
  DEPENDS ${DTR_IDL}
  COMMENT "fastddsgen: generating the DTR types from idl/dtr.idl"
  VERBATIM)

# Generated code: no -Werror (not ours to fix); consumers include <dtr/msg/dtr.h>.
add_library(dtr_msg ${DTR_MSG_FILES})
add_library(dtr::msg ALIAS dtr_msg)
# dtr.h includes <fastrtps/utils/fixed_size_string.hpp> (a header-only template): the include
# folder of Fast DDS, not its library.
target_include_directories(dtr_msg SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen ${DTR_IDL_OUT}
  $<TARGET_PROPERTY:fastrtps,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(dtr_msg PUBLIC fastcdr)

add_library(dtr_idl ${DTR_IDL_FILES})
add_library(dtr::idl ALIAS dtr_idl)
target_link_libraries(dtr_idl PUBLIC dtr::msg fastrtps fastcdr)

foreach(t dtr_msg dtr_idl)
  target_compile_features(${t} PUBLIC cxx_std_17)
  target_compile_options(${t} PRIVATE -w)
  if(DTR_SANITIZE)
    target_compile_options(${t} PRIVATE -fsanitize=${DTR_SANITIZE})
  endif()
endforeach()
