#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

Result<std::size_t> RecordedDataset::find_scene(const std::string& name) const {
  std::string known;
  for (std::size_t i = 0; i < scenes().size(); ++i) {
    if (scenes()[i].name == name) return i;
    known += (i == 0 ? "" : ", ") + scenes()[i].name;
  }
  return Status::not_found("no scene '" + name + "' in the dataset (scenes: " + (known.empty() ? "none" : known) + ")");
}

}  // namespace actformer::datasets
