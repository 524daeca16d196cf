#include "recording/schemas/schema_of.h"

#include <set>
#include <string>

#include <google/protobuf/descriptor.pb.h>

namespace actformer::recording {
namespace {

// Appends `file` after everything it imports, each file once.
void add_with_imports(const google::protobuf::FileDescriptor& file, std::set<std::string>& added,
                      google::protobuf::FileDescriptorSet& set) {
  if (!added.insert(file.name()).second) return;
  for (int i = 0; i < file.dependency_count(); ++i) add_with_imports(*file.dependency(i), added, set);
  file.CopyTo(set.add_file());
}

}  // namespace

Schema schema_of(const google::protobuf::Descriptor& type) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> added;
  add_with_imports(*type.file(), added, set);
  return {type.full_name(), "protobuf", set.SerializeAsString()};
}

}  // namespace actformer::recording
