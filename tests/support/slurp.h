#pragma once
// The whole text of a file (a process log, a JSON summary); "" if it cannot
// be read. tail(): its last `lines` lines, for a failure message.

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

inline std::string tail(const std::string& path, int lines) {
  const std::string text = slurp(path);
  std::size_t at = text.size();
  for (int n = 0; n <= lines && at > 0;) {
    if (text[--at] == '\n') ++n;
  }
  return "--- " + path + " (end) ---\n" + text.substr(at == 0 ? 0 : at + 1);
}

}  // namespace actformer::testing
