#pragma once
// A fresh DDS-Security folder from scripts/make-certs: `dir` emptied, then
// written with `options` (e.g. "--agents 2"); the script's output goes to
// <dir>.log. True iff the script succeeded.

#include <cstdlib>
#include <filesystem>
#include <string>

namespace actformer::testing {

inline bool make_certs(const std::string& dir, const std::string& options) {
  std::filesystem::remove_all(dir);
  const std::string command = std::string(ACTFORMER_SOURCE_DIR) + "/scripts/make-certs " + dir + " " + options + " > " + dir + ".log 2>&1";
  return std::system(command.c_str()) == 0;
}

}  // namespace actformer::testing
