# Turns a text file into a C++ source defining a string_view function (cmake -P).
#   -DINPUT=<file> -DOUTPUT=<file.cpp> -DFUNCTION=<qualified name> -DHEADER=<include>
file(READ ${INPUT} content)
string(FIND "${content}" ")LIVE_EMBED\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )LIVE_EMBED\"")
endif()
file(WRITE ${OUTPUT} "// Generated from ${INPUT} by host/cmake_embed.cmake.\n#include \"${HEADER}\"\n\n"
  "std::string_view ${FUNCTION}() {\n  return R\"LIVE_EMBED(${content})LIVE_EMBED\";\n}\n")
