#include "datasets/open_dataset.h"

#include "datasets/opv2v_dataset.h"
#include "datasets/v2x_sim_dataset.h"

namespace actformer::datasets {

Result<std::shared_ptr<const RecordedDataset>> open_recorded_dataset(DatasetFormat format, const std::string& root, const std::string& collection,
                                                                     const std::string& scene) {
  if (format == DatasetFormat::kV2xSim) {
    auto dataset = V2xSimDataset::open(root, collection);
    if (!dataset.is_ok()) return dataset.status();
    return std::shared_ptr<const RecordedDataset>(*dataset);
  }
  auto dataset = Opv2vDataset::open(root, collection, scene);
  if (!dataset.is_ok()) return dataset.status();
  return std::shared_ptr<const RecordedDataset>(*dataset);
}

const char* default_collection(DatasetFormat format) { return format == DatasetFormat::kV2xSim ? "v2.0-mini" : "test"; }

}  // namespace actformer::datasets
