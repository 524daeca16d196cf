#include "datasets/text_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/core/whole_file.h"

namespace actformer::datasets {

Result<std::string> read_text_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return Status::not_found(path + ": missing");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::io(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::io(path + ": cannot read");
  return text.str();
}

Status write_text_file(const std::string& path, const std::string& text) {
  std::error_code error;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), error);
  if (error) return Status::io("cannot create the folder of " + path + ": " + error.message());
  return write_whole_file(path, text);
}

}  // namespace actformer::datasets
