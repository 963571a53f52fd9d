# cmake -DIN=FILE -DOUT=FILE.cc -DNAME=kName -P embed_text.cmake: the text of IN as
# `const char NAME[]` (namespace copo::evaluation) in OUT, so that the binary carries the
# file and looks nothing up at run time.
file(READ "${IN}" text)
string(FIND "${text}" ")copo_text\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw string's end marker )copo_text\"")
endif()
file(WRITE "${OUT}"
  "// Generated from ${IN} by evaluation/embed_text.cmake: edit that file, not this one.\n"
  "namespace copo::evaluation {\n"
  "extern const char ${NAME}[];\n"
  "const char ${NAME}[] = R\"copo_text(${text})copo_text\";\n"
  "}  // namespace copo::evaluation\n")
