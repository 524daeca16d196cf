#include "datasets/dataset_format.h"

#include "common/core/name_table.h"

namespace actformer::datasets {
namespace {

constexpr NameTable<DatasetFormat, 2> kFormats{"dataset format",
                                                {{{DatasetFormat::kV2xSim, "v2x-sim"}, {DatasetFormat::kOpv2v, "opv2v"}}}};

}  // namespace

const char* name_of(DatasetFormat format) { return kFormats.name(format); }
Result<DatasetFormat> parse_dataset_format(std::string_view name) { return kFormats.parse(name); }
std::string dataset_format_names() { return kFormats.known(); }

}  // namespace actformer::datasets
