# Writes OUTPUT: a C++ source defining `const std::string& NAMESPACE::FUNCTION()`,
# the bytes of INPUT (run with cmake -P at build time).
file(READ ${INPUT} hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," chars "${hex}")
string(LENGTH "${hex}" hex_length)
math(EXPR length "${hex_length} / 2")
file(WRITE ${OUTPUT} "#include <string>\nnamespace ${NAMESPACE} {\nnamespace {\nconst char kBytes[] = {${chars} 0};\n}\nconst std::string& ${FUNCTION}() {\n  static const std::string bytes(kBytes, ${length});\n  return bytes;\n}\n}  // namespace ${NAMESPACE}\n")
