#include "common/pubsub/faults/fault_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace actformer::pubsub {
namespace {

Result<double> parse_number(const std::string& key, const std::string& value, double low, double high) {
  char* end = nullptr;
  const double number = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(number) || number < low || number > high) {
    std::ostringstream message;
    message << "fault '" << key << "' must be a number in [" << low << ", " << high << "], got '" << value << "'";
    return Status::invalid_argument(message.str());
  }
  return number;
}

Status set(FaultSpec& spec, const std::string& key, const std::string& value) {
  if (key == "peer") {
    if (value.empty()) return Status::invalid_argument("fault 'peer' needs a node name, e.g. peer=agent_2");
    spec.peers.push_back(value);
    return Status::ok();
  }
  if (key == "from") {
    if (value.empty()) return Status::invalid_argument("fault 'from' needs a node name, e.g. from=agent_2");
    spec.from.push_back(value);
    return Status::ok();
  }
  if (key == "signals") {
    if (value != "0" && value != "1") return Status::invalid_argument("fault 'signals' must be 0 or 1, got '" + value + "'");
    spec.signals = value == "1";
    return Status::ok();
  }
  if (key == "seed") {
    char* end = nullptr;
    const unsigned long long seed = std::strtoull(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || value[0] == '-') return Status::invalid_argument("fault 'seed' must be a non-negative integer, got '" + value + "'");
    spec.seed = seed;
    return Status::ok();
  }
  struct Field {
    const char* name;
    double FaultSpec::*member;
    double high;
  };
  static constexpr Field kFields[] = {{"drop", &FaultSpec::drop, 1},           {"dup", &FaultSpec::dup, 1},
                                      {"corrupt", &FaultSpec::corrupt, 1},     {"corrupt_any", &FaultSpec::corrupt_any, 1},
                                      {"delay_ms", &FaultSpec::delay_ms, 10000},
                                      {"jitter_ms", &FaultSpec::jitter_ms, 10000}, {"partition_at_s", &FaultSpec::partition_at_s, 86400},
                                      {"partition_s", &FaultSpec::partition_s, 86400}};
  for (const Field& field : kFields) {
    if (key != field.name) continue;
    auto number = parse_number(key, value, 0, field.high);
    if (!number.is_ok()) return number.status();
    spec.*field.member = *number;
    return Status::ok();
  }
  return Status::invalid_argument("unknown fault '" + key +
                                  "' (known: drop, dup, corrupt, corrupt_any, delay_ms, jitter_ms, partition_at_s, partition_s, signals, seed, peer, from)");
}

}  // namespace

Result<FaultSpec> FaultSpec::parse(const std::string& text) {
  FaultSpec spec;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    item.erase(std::remove_if(item.begin(), item.end(), [](unsigned char c) { return std::isspace(c); }), item.end());
    if (item.empty()) continue;
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos) return Status::invalid_argument("fault '" + item + "' needs a value, e.g. drop=0.1");
    if (Status s = set(spec, item.substr(0, equals), item.substr(equals + 1)); !s.is_ok()) return s;
  }
  return spec;
}

bool FaultSpec::any() const {
  return drop > 0 || dup > 0 || corrupt > 0 || corrupt_any > 0 || delay_ms > 0 || jitter_ms > 0 || partition_s > 0 || signals;
}

bool FaultSpec::applies_to(const std::string& node_name) const {
  return peers.empty() || std::find(peers.begin(), peers.end(), node_name) != peers.end();
}

bool FaultSpec::hits_datagrams_of(const std::string& sender) const {
  return from.empty() || std::find(from.begin(), from.end(), sender) != from.end();
}

std::string FaultSpec::to_string() const {
  std::ostringstream text;
  text << std::setprecision(12) << "drop=" << drop << ",dup=" << dup << ",corrupt=" << corrupt << ",corrupt_any=" << corrupt_any << ",delay_ms=" << delay_ms << ",jitter_ms=" << jitter_ms
       << ",partition_at_s=" << partition_at_s << ",partition_s=" << partition_s << ",signals=" << signals << ",seed=" << seed;
  for (const std::string& peer : peers) text << ",peer=" << peer;
  for (const std::string& sender : from) text << ",from=" << sender;
  return text.str();
}

}  // namespace actformer::pubsub
