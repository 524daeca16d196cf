// actformer_ego: the ego vehicle. The wiring: the simulator (a WorldFeed
// and simulated sensors) feeds an EgoNode, which selects, requests, fuses,
// detects and publishes; a Grader (ground truth, AP) and a FrameRecorder
// (records, pictures) observe each finished frame, and with --mcap or
// --foxglove-ws a RunRecorder (recording/run) turns it into channels. The
// role is sim_harness/roles/ego_role.h; the flags, ego_flags.h.
//
//   actformer_ego --mode active --records run/records.pb --pictures run/png
//   actformer_ego --id 2 --mode active        (vehicle 2 is an ego too)

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "common/core/frame_allocator.h"
#include "common/config/vocabulary.h"
#include "common/pubsub/dds/dds_node.h"
#include "common/pubsub/messages.h"
#include "sim_harness/roles/ego_role.h"
#include "sim_harness/replay/replay_vehicle.h"

namespace {

// Errors at startup: logged, exit status 2.
int refuse(const actformer::Status& status) {
  spdlog::error("{}", status.message());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace actformer;
  keep_frame_buffers_in_heap();
  CLI::App app{"ActFormer-DDS ego"};
  roles::EgoRoleFlags flags;
  sim::VehicleFlags vehicle_flags;
  replay::DatasetFlags dataset;
  pubsub::TransportOptions transport;
  replay::add_vehicle_source_flags(app, vehicle_flags, dataset, /*with_model=*/false);
  roles::add_ego_role_flags(app, flags);
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto backbone = config::parse_backbone_kind(vehicle_flags.backbone);
  if (!backbone.is_ok()) return refuse(backbone.status());
  auto options = ego::resolve_ego_options(flags.ego, *backbone);
  if (!options.is_ok()) return refuse(options.status());
  auto vehicle = replay::vehicle_for(vehicle_flags, dataset, options->ego_id, &options->model);
  if (!vehicle.is_ok()) return refuse(vehicle.status());
  auto dds = pubsub::open_dds_node(pubsub::ego_node_name(options->ego_id), transport);
  if (!dds.is_ok()) return refuse(dds.status());
  auto role = roles::EgoRole::create(flags, *options, *dds, *vehicle, vehicle->sensors);
  if (!role.is_ok()) return refuse(role.status());
  pubsub::install_stop_handlers();
  spdlog::info("{} up: mode {}, scenario '{}'", dds->name, flags.ego.mode, vehicle->scenario.name());
  (*role)->run();
  (*role)->finish();
  dds->write_traffic();
  return 0;
}
