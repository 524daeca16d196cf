#include "common/config/config_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace actformer::config {

Result<std::string> read_config_file(const std::string& path, std::size_t max_bytes) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error) return Status::io(path + ": " + error.message());
  if (!std::filesystem::is_regular_file(status)) return Status::invalid_argument(path + ": not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return Status::io(path + ": " + error.message());
  if (size > max_bytes) {
    return Status::invalid_argument(path + ": larger than " + std::to_string(max_bytes) + " bytes (" + std::to_string(size) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::io(path + ": cannot open");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) return Status::io(path + ": short read");
  return text;
}

}  // namespace actformer::config
