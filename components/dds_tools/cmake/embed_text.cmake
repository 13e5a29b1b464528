# cmake -DIN=file -DOUT=file.cpp -DNAME=function -P embed_text.cmake
# Writes a C++ source defining `const std::string& NAME()` that returns the file's text, so
# an installed binary carries the IDL it was built from.
file(READ ${IN} text)
string(FIND "${text}" ")dtr_embedded\"" bad)
if(NOT bad EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter")
endif()
file(WRITE ${OUT}.tmp "// Generated from ${IN} by embed_text.cmake; do not edit.\n#include <string>\n\nnamespace dtr::tools {\nconst std::string& ${NAME}() {\n  static const std::string text = R\"dtr_embedded(${text})dtr_embedded\";\n  return text;\n}\n}  // namespace dtr::tools\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
