#pragma once
// Opens a recorded dataset by format, for a caller that takes the format
// from a flag (a dataset clock, a launcher): V2X-Sim with `collection` as
// the version folder of its tables ("v2.0-mini"), OPV2V with `collection`
// as the split folder ("test") and `scene` restricting it to one scenario
// (empty: all of them; V2X-Sim always reads every scene of its tables).

#include <memory>
#include <string>

#include "datasets/dataset_format.h"
#include "datasets/recorded_dataset.h"

namespace actformer::datasets {

Result<std::shared_ptr<const RecordedDataset>> open_recorded_dataset(DatasetFormat format, const std::string& root, const std::string& collection,
                                                                     const std::string& scene = "");
// The collection a format's exports use by default: "v2.0-mini", "test".
const char* default_collection(DatasetFormat format);

}  // namespace actformer::datasets
