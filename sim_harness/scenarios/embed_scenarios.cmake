# Writes OUTPUT: a C++ source mapping each scenario name to its text.
set(body "#include <map>\n#include <string>\nnamespace actformer::sim {\nconst std::map<std::string, std::string>& builtin_scenario_texts() {\n  static const std::map<std::string, std::string> texts = {\n")
foreach(file ${FILES})
  get_filename_component(name ${file} NAME_WE)
  file(READ ${file} text)
  string(APPEND body "    {\"${name}\", R\"pbtxt(${text})pbtxt\"},\n")
endforeach()
string(APPEND body "  };\n  return texts;\n}\n}  // namespace actformer::sim\n")
file(WRITE ${OUTPUT} "${body}")
