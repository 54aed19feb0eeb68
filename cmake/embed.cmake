# embed_text_file(TARGET_VAR FILE SYMBOL): writes a .cpp that defines `std::string_view SYMBOL()` returning the file's
# bytes, so the binary carries its reference data (the paper's published values) and needs no install tree.
function(embed_text_file out_var input symbol)
  file(READ "${input}" content HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${content}")
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cpp")
  file(WRITE "${out}.in"
    "// Generated from ${input}; do not edit.\n#include <string_view>\nnamespace cmgatlas::embedded {\n"
    "static const char kData[] = {${bytes} '\\0'};\n"
    "std::string_view ${symbol}() { return {kData, sizeof(kData) - 1}; }\n}\n")
  configure_file("${out}.in" "${out}" COPYONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${input}")
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()
