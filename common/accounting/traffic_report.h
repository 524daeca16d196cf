#pragma once
// Writes a node's traffic totals (BandwidthMeter) as JSON, for the launcher
// and the accounting check: {"node": ..., "totals": [...]}.

#include <string>

#include "common/accounting/bandwidth_meter.h"
#include "common/core/status.h"

namespace actformer::accounting {

Status write_traffic_json(const BandwidthMeter& meter, const std::string& node, const std::string& path);

}  // namespace actformer::accounting
