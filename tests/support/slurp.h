#pragma once
// The whole text of a file (a process log, a JSON summary); "" if it cannot be read.

#include <fstream>
#include <sstream>
#include <string>

namespace actformer::testing {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace actformer::testing
