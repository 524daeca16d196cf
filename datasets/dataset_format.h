#pragma once
// The recorded-dataset formats the project reads and writes, by name: one
// name table, used by command lines (--format), logs and errors alike.
// Parsing refuses an unknown name with the list of known ones.

#include <string>
#include <string_view>

#include "common/core/status.h"

namespace actformer::datasets {

enum class DatasetFormat {
  kV2xSim = 0,  // V2X-Sim 2.0: nuScenes-style JSON tables, sweeps/<CHANNEL>/...
  kOpv2v = 1,   // OPV2V: <split>/<scenario>/<cav_id>/%06d.yaml and %06d_camera<i>.png
};

const char* name_of(DatasetFormat format);  // "v2x-sim", "opv2v"
Result<DatasetFormat> parse_dataset_format(std::string_view name);
std::string dataset_format_names();  // "v2x-sim or opv2v"

}  // namespace actformer::datasets
