# Writes OUTPUT: a C++ source defining shipped_selector_bytes(), the bytes of INPUT.
file(READ ${INPUT} hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," chars "${hex}")
string(LENGTH "${hex}" hex_length)
math(EXPR length "${hex_length} / 2")
file(WRITE ${OUTPUT} "#include <string>\nnamespace actformer::selection {\nnamespace {\nconst char kBytes[] = {${chars} 0};\n}\nconst std::string& shipped_selector_bytes() {\n  static const std::string bytes(kBytes, ${length});\n  return bytes;\n}\n}  // namespace actformer::selection\n")
