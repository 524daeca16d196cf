// Writes the fuzz targets' seed corpora: real messages of an in-process run
// of the real nodes in the fuzz context (fuzz_context.h), serialized as a
// DDS writer sends them, one file per sample, into <out>/<target>/.
//
//   fuzz_make_seeds OUT_DIR

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "agent/agent_node.h"
#include "common/codec/mask_codec.h"
#include "common/pubsub/frame_path_report.h"
#include "common/pubsub/inproc/inproc_bus.h"
#include "common/sampling/pillar_samples.h"
#include "fuzz/dataset_seeds.h"
#include "fuzz/fuzz_context.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/world/world.h"

using namespace actformer;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& dir, const std::string& name, const std::vector<uint8_t>& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

template <class T>
void write_sample(const fs::path& dir, const std::string& name, const T& sample) {
  // Checksum 0 ("not computed"): mutations then reach the decoders instead of
  // stopping at the checksum; the checksum path has its own unit test.
  std::vector<uint8_t> bytes = pubsub::type_support<T>().serialize(&sample);
  if (bytes.size() >= 8) std::fill(bytes.end() - 4, bytes.end(), 0);
  write(dir, name, bytes);
}

template <class V>
void append(std::vector<uint8_t>& out, V value) {
  const auto* p = reinterpret_cast<const uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof value);
}

void codec_seeds(const fs::path& out, const msg::FeatureResponse& response, int channels) {
  int k = 0;
  for (const msg::CameraFeatures& cam : response.cameras()) {
    std::vector<uint8_t> bytes;
    append<int32_t>(bytes, cam.codec());
    append<int16_t>(bytes, static_cast<int16_t>(channels));
    append<uint16_t>(bytes, static_cast<uint16_t>(cam.payload().size() / 2 / channels));
    append<uint16_t>(bytes, static_cast<uint16_t>(cam.scales().size()));
    for (float s : cam.scales()) append(bytes, s);
    bytes.insert(bytes.end(), cam.payload().begin(), cam.payload().end());
    if (cam.payload().size() / 2 / channels < 65536) write(out / "feature_decoder", "camera_" + std::to_string(k++), bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  spdlog::set_level(spdlog::level::warn);
  const fs::path out = argv[1];
  const fuzz::Context context;

  // An agent answers the ego's requests of frame 3.
  auto hub = std::make_shared<pubsub::InProcessHub>();
  pubsub::InProcessBus agent_bus{"agent_1", hub}, ego_bus{"ego_0", hub};
  std::vector<msg::AgentPose> poses;
  std::vector<msg::FeatureResponse> responses;
  auto pose_sub = *ego_bus.subscribe(pubsub::topics::kAgentPose, [&](const msg::AgentPose& p, const pubsub::SampleInfo&) { poses.push_back(p); });
  auto response_sub = *ego_bus.subscribe(pubsub::topics::feature_response_for(0),
                                         [&](const msg::FeatureResponse& r, const pubsub::SampleInfo&) { responses.push_back(r); });
  auto requests = *ego_bus.publisher(pubsub::topics::query_request_for(1));
  agent::AgentOptions options;
  options.agent_id = 1;
  options.feature_model = context.model.name();
  options.feature_model_digest = context.model.digest;  // the fuzzed ego decodes with this model
  auto agent = agent::AgentNode::create(agent_bus, options, std::make_shared<testing::FakeSensors>(1, fuzz::agent_pose(), context.model));
  if (!agent.is_ok()) return 1;
  (*agent)->on_frame({fuzz::kFrame, 0, false});
  for (bool whole : {false, true}) {
    const msg::QueryRequest request = context.request(whole);
    write_sample(out / "query_request", whole ? "whole_maps" : "sampled", request);
    (void)requests.write(request);
  }
  hub->drain();
  // The agent's report of its frame paths.
  auto report = pubsub::FramePathReport::create(agent_bus);
  if (!report.is_ok()) return 1;
  (*agent)->declare_paths(**report);
  write_sample(out / "node_ready", "agent_1", (*report)->current());
  for (std::size_t i = 0; i < poses.size(); ++i) write_sample(out / "agent_pose", "pose_" + std::to_string(i), poses[i]);
  for (const msg::FeatureResponse& r : responses) {
    write_sample(out / "feature_response", "response_" + std::to_string(r.request_id()) + "_part_" + std::to_string(r.part()), r);
    codec_seeds(out, r, context.model.channels());
  }

  // Masks and support pixels of the sampled request.
  const msg::QueryRequest sampled = context.request(false);
  for (const msg::CameraMask& mask : sampled.cameras()) {
    std::vector<uint8_t> bytes = {2500 & 0xff, 2500 >> 8, 0, static_cast<uint8_t>(mask.encoding())};
    bytes.insert(bytes.end(), mask.data().begin(), mask.data().end());
    write(out / "mask_decoder", "camera_" + std::to_string(mask.camera_id()), bytes);
  }
  for (const auto& [camera, cells] : context.cells) {
    const ego::CameraSelection& sel = context.frame.selections[camera];
    auto projector = geometry::CameraProjector::create(sel.camera.camera, fuzz::agent_pose(), fuzz::ego_pose());
    const sampling::PillarSamples points = sampling::project_pillars(fuzz::grid(), *projector, cells);
    std::vector<uint8_t> bytes = {20 - 1, 12 - 1, 8 - 1};  // the 160 x 96 camera's 20 x 12 map, stride 8
    for (std::size_t i = 0; i < points.points.size() && i < 4096; ++i) {
      append(bytes, points.points[i].x());
      append(bytes, points.points[i].y());
    }
    write(out / "support_pixels", "camera_" + std::to_string(camera), bytes);
  }

  // WorldStates of the real world, and the built-in scenario texts.
  auto world = sim::World::create(fuzz::world_scenario(*sim::load_scenario("intersection")));
  if (!world.is_ok()) return 1;
  for (int f = 0; f < 3; ++f, world->step()) write_sample(out / "world_state", "frame_" + std::to_string(f), world->to_message());
  for (const std::string& name : sim::builtin_scenario_names()) {
    const fs::path source = fs::path(ACTFORMER_SOURCE_DIR) / "sim_harness/scenarios" / (name + ".pbtxt");
    fs::create_directories(out / "scenario_text");
    fs::copy_file(source, out / "scenario_text" / name, fs::copy_options::overwrite_existing);
  }
  // What a viewer sends the live view: subscribe and unsubscribe as the protocol spells them.
  const std::pair<const char*, const char*> viewer_requests[] = {
      {"subscribe", R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3},{"id":2,"channelId":4}]})"},
      {"unsubscribe", R"({"op":"unsubscribe","subscriptionIds":[1,2]})"},
      {"unknown_op", R"({"op":"advertise","channels":[]})"}};
  for (const auto& [name, text] : viewer_requests) {
    const std::string_view t(text);
    write(out / "foxglove_request", name, std::vector<uint8_t>(t.begin(), t.end()));
  }
  // The recorded datasets' tables and frame files, as our writers write them.
  fuzz::write_dataset_seeds(out.string());
  std::printf("seeds in %s: %zu poses, %zu responses\n", out.c_str(), poses.size(), responses.size());
  return 0;
}
