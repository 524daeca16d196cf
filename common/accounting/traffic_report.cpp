#include "common/accounting/traffic_report.h"

#include <fstream>

#include <nlohmann/json.hpp>

namespace actformer::accounting {

Status write_traffic_json(const BandwidthMeter& meter, const std::string& node, const std::string& path) {
  const nlohmann::json report = {{"node", node}, {"totals", meter.snapshot().to_json()["totals"]}};
  std::ofstream out(path);
  out << report.dump(2) << "\n";
  return out ? Status::ok() : Status::io(path + ": cannot write");
}

}  // namespace actformer::accounting
