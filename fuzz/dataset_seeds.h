#pragma once
// Seeds for the dataset readers' fuzzers, written by the readers' own
// writers from a small made-up capture (two agents, two cameras, two boxes):
// <out>/v2x_sim_tables/tables (the thirteen tables, NUL-separated) and
// <out>/opv2v_frame/frame_<cav> (one cav's frame file).

#include <string>

namespace actformer::fuzz {

void write_dataset_seeds(const std::string& out);

}  // namespace actformer::fuzz
