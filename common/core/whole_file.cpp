#include "common/core/whole_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace actformer {

Status write_whole_file(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(gethostid());
  if (!(std::ofstream(temporary) << text)) return Status::io(temporary + ": cannot write");
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) return Status::io(path + ": " + error.message());
  return Status::ok();
}

}  // namespace actformer
