#include "sim_harness/link_check/link_check.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "common/process/child_process.h"
#include "common/pubsub/dds/dds_bus.h"

namespace actformer::link_check {
namespace {

using Clock = std::chrono::steady_clock;

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

Status write_file(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  return out ? Status::ok() : Status::io("cannot write " + path);
}

Status write_report(const Options& options, const pubsub::Bus& bus, std::size_t serialized_size) {
  const nlohmann::json report = {{"node", bus.node_name()},
                                 {"transport", pubsub::transport_kind_name(options.transport.kind)},
                                 {"serialized_size", serialized_size},
                                 {"traffic", bus.meter().snapshot().to_json()}};
  const std::string text = report.dump(2);
  return write_file(options.report_path, text.data(), text.size());
}

int fail(const Status& status) {
  spdlog::error("{}", status.to_string());
  return status.code() == ErrorCode::kTimeout ? 3 : 2;
}

template <class Predicate>
bool wait_until(double timeout_s, Predicate done) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace

msg::FeatureResponse make_probe_response(std::size_t payload_bytes, uint64_t seed) {
  uint64_t state = seed;
  msg::CameraFeatures camera;
  camera.camera_id(3);
  camera.codec(msg::CODEC_FP16);
  camera.layout(msg::PAYLOAD_POINTS);
  camera.validity(std::vector<uint8_t>(payload_bytes / 512 + 1, 0xA5));
  camera.scales({0.5f, 0.25f});
  std::vector<uint8_t> payload(payload_bytes);
  for (uint8_t& byte : payload) byte = static_cast<uint8_t>(splitmix64(state) >> 56);
  camera.payload(std::move(payload));

  msg::FeatureResponse response;
  response.request_id(seed);
  response.agent_id(1);
  response.ego_id(0);
  response.frame_id(42);
  response.status(msg::RESPONSE_OK);
  response.cameras({std::move(camera)});
  return response;
}

int run_sender(const Options& options) {
  auto bus = pubsub::DdsBus::create("link_sender", options.transport);
  if (!bus.is_ok()) return fail(bus.status());
  auto publisher = (*bus)->publisher(pubsub::Topic<msg::FeatureResponse>{options.topic, pubsub::TopicQos::kFeatureResponse});
  if (!publisher.is_ok()) return fail(publisher.status());
  if (!wait_until(options.timeout_s, [&] { return publisher->matched_readers() > 0; })) {
    return fail(Status::timeout("no receiver matched on " + options.topic));
  }
  const msg::FeatureResponse sample = make_probe_response(options.payload_bytes, options.seed);
  if (Status s = publisher->write(sample); !s.is_ok()) return fail(s);
  if (Status s = publisher->wait_for_acknowledgments(std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000)));
      !s.is_ok()) {
    return fail(s);
  }
  const auto& payload = sample.cameras().at(0).payload();
  if (!options.payload_path.empty()) {
    if (Status s = write_file(options.payload_path, payload.data(), payload.size()); !s.is_ok()) return fail(s);
  }
  const std::size_t size = pubsub::type_support<msg::FeatureResponse>().serialized_size(&sample);
  if (Status s = write_report(options, **bus, size); !s.is_ok()) return fail(s);
  spdlog::info("sent {} bytes serialized ({} payload) over {}", size, payload.size(),
               pubsub::transport_kind_name(options.transport.kind));
  return 0;
}

int run_receiver(const Options& options) {
  auto bus = pubsub::DdsBus::create("link_receiver", options.transport);
  if (!bus.is_ok()) return fail(bus.status());
  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<msg::FeatureResponse> received;
  auto subscription = (*bus)->subscribe(
      pubsub::Topic<msg::FeatureResponse>{options.topic, pubsub::TopicQos::kFeatureResponse},
      [&](const msg::FeatureResponse& sample, const pubsub::SampleInfo&) {
        std::lock_guard lock(mutex);
        if (!received) received = sample;
        arrived.notify_all();
      });
  if (!subscription.is_ok()) return fail(subscription.status());
  {
    std::unique_lock lock(mutex);
    if (!arrived.wait_for(lock, std::chrono::duration<double>(options.timeout_s), [&] { return received.has_value(); })) {
      return fail(Status::timeout("no sample on " + options.topic));
    }
  }
  if (received->cameras().size() != 1) return fail(Status::invalid_argument("probe sample must carry one camera"));
  const auto& payload = received->cameras()[0].payload();
  if (!options.payload_path.empty()) {
    if (Status s = write_file(options.payload_path, payload.data(), payload.size()); !s.is_ok()) return fail(s);
  }
  const std::size_t size = pubsub::type_support<msg::FeatureResponse>().serialized_size(&*received);
  if (Status s = write_report(options, **bus, size); !s.is_ok()) return fail(s);
  spdlog::info("received {} bytes serialized ({} payload)", size, payload.size());
  // Linger briefly so the sender's acknowledgement wait sees our ACKNACK.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}

int run_pair(const std::string& self_path, const Options& options, const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  auto args_for = [&](const std::string& role) {
    return std::vector<std::string>{self_path, role,
                                    "--transport", pubsub::transport_kind_name(options.transport.kind),
                                    "--domain", std::to_string(options.transport.domain_id),
                                    "--topic", options.topic,
                                    "--bytes", std::to_string(options.payload_bytes),
                                    "--seed", std::to_string(options.seed),
                                    "--timeout", std::to_string(options.timeout_s),
                                    "--report", out_dir + "/" + role + ".json",
                                    "--payload-out", out_dir + "/" + role + ".payload"};
  };
  auto receiver = process::ChildProcess::spawn(args_for("recv"), out_dir + "/recv.log");
  if (!receiver.is_ok()) return fail(receiver.status());
  auto sender = process::ChildProcess::spawn(args_for("send"), out_dir + "/send.log");
  if (!sender.is_ok()) return fail(sender.status());
  const auto limit = std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000) + 5000);
  const std::optional<int> send_rc = sender->wait_for(limit), recv_rc = receiver->wait_for(limit);
  if (send_rc != 0 || recv_rc != 0) {
    spdlog::error("link check failed: sender exit {}, receiver exit {} (logs in {})", send_rc.value_or(-1),
                  recv_rc.value_or(-1), out_dir);
    return 2;
  }
  std::printf("%-10s %-9s %10s %16s %16s\n", "side", "transport", "samples", "payload_bytes", "rtps_overhead");
  for (const auto& [role, direction] : {std::pair{"send", "sent"}, std::pair{"recv", "received"}}) {
    std::ifstream in(out_dir + "/" + role + ".json");
    const nlohmann::json report = nlohmann::json::parse(in);
    for (const auto& entry : report["traffic"]["totals"]) {
      if (entry["direction"] != direction) continue;
      std::printf("%-10s %-9s %10llu %16llu %16llu\n", role, report["transport"].get<std::string>().c_str(),
                  entry["samples"].get<unsigned long long>(), entry["payload_bytes"].get<unsigned long long>(),
                  entry["overhead_bytes"].get<unsigned long long>());
    }
  }
  return 0;
}

}  // namespace actformer::link_check
