// actformer_ego: the ego vehicle. The wiring: the simulator (a WorldFeed
// and simulated sensors) feeds an EgoNode, which selects, requests, fuses,
// detects and publishes; a Grader (ground truth, AP) and a FrameRecorder
// (records, pictures) observe each finished frame.
//
//   actformer_ego --mode active --records run/records.pb --pictures run/png

#include <atomic>
#include <fstream>
#include <future>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "common/core/whole_file.h"
#include "common/accounting/traffic_report.h"
#include "common/core/worker.h"
#include "common/pubsub/dds/dds_bus.h"
#include "common/pubsub/dds/transport_cli.h"
#include "common/pubsub/link_stats_publisher.h"
#include "common/pubsub/messages.h"
#include "common/selection/selector_weights.h"
#include "common/config/scenario_loader.h"
#include "ego/ego_node.h"
#include "ego/frame_recorder.h"
#include "sim_harness/grading/grader.h"
#include "sim_harness/scenarios/builtin_scenarios.h"
#include "sim_harness/sensors/vehicle_sensors.h"
#include "sim_harness/sensors/world_feed.h"

int main(int argc, char** argv) {
  using namespace actformer;
  CLI::App app{"ActFormer-DDS ego"};
  ego::EgoOptions options;
  ego::RecorderOptions recorder_options;
  std::string scenario_name = sim::kDefaultScenario, model_path, weights_path, mode = "active", codec = "fp16", selector = "learned";
  std::string stats_path;
  double idle_exit_s = 0;
  app.add_option("--scenario", scenario_name, "built-in name or .pbtxt path");
  app.add_option("--model", model_path, "feature model of the ego's own features (default: built-in model)");
  std::vector<std::string> partner_model_paths;
  std::string backbone_kind = "sim", onnx_path;
  app.add_option("--partner-model", partner_model_paths, "a further feature model partners may advertise (repeatable)");
  app.add_option("--backbone", backbone_kind, "the ego's own backbone: sim or onnx")->check(CLI::IsMember({"sim", "onnx"}));
  app.add_option("--onnx", onnx_path, "ONNX network for --backbone onnx (its features follow --model)");
  app.add_option("--mode", mode, "single, all_hit, active or feature_map");
  app.add_option("--eps", options.eps, "selection threshold on I")->check(CLI::Range(1e-6, 0.999999));
  app.add_option("--codec", codec, "fp32, fp16, int8 or projected (the feature model's k-channel projection)")
      ->check(CLI::IsMember({"fp32", "fp16", "int8", "projected"}));
  app.add_option("--reliable-range-m", options.reliable_range_m, "geometric prior: the ego trusts its own view up to this range");
  app.add_option("--max-cameras-per-cell", options.max_partner_cameras_per_cell, "active: ask at most this many partner cameras per cell (default: 3 learned, 2 prior)")
      ->check(CLI::Range(1, 1000));
  std::string fusion_rule = "evidence_mean";
  app.add_option("--fusion", fusion_rule, "how cars combine: sum (evidence adds up) or evidence_mean (beliefs weighted by confidence)")
      ->check(CLI::IsMember({"sum", "evidence_mean"}));
  app.add_option("--fusion-prior", options.fusion.prior_weight, "evidence_mean: weight of the 'nothing seen' prior")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--fusion-range-m", options.fusion.confident_range_m, "evidence_mean: range at which a sample counts half (<= 0: off)");
  std::string byte_budget;
  app.add_option("--byte-budget", byte_budget,
                 "active: bytes each partner's response may cost per frame, or 'auto' to derive it from the link and the frame deadline")
      ->check([](const std::string& v) {
        if (v == "auto") return std::string();
        try {
          std::size_t used = 0;
          const long long n = std::stoll(v, &used);
          if (used == v.size() && n > 0) return std::string();
        } catch (const std::exception&) {
        }
        return "must be a positive byte count or 'auto', got '" + v + "'";
      });
  app.add_option("--selector", selector, "active: learned (the selection head) or prior (the geometric prior)")
      ->check(CLI::IsMember({"learned", "prior"}));
  app.add_option("--selector-weights", weights_path, "learned: SelectorWeights (binary Protobuf) instead of the shipped ones");
  app.add_option("--pose-deadline-ms", options.pose_deadline_ms, "wait this long for partners' poses");
  app.add_option("--max-partner-age-ms", options.max_partner_age_ms,
                 "do not ask a partner whose capture is this much older or newer than the ego's (needs synchronized clocks)")
      ->check(CLI::PositiveNumber);
  app.add_option("--frame-deadline-ms", options.frame_deadline_ms, "wait this long for responses after the requests");
  app.add_option("--records", recorder_options.record_path, "length-delimited FrameRecord file");
  app.add_option("--pictures", recorder_options.picture_dir, "folder for PNGs");
  app.add_option("--picture-every", recorder_options.picture_every, "frames between pictures");
  app.add_option("--stats", stats_path, "write final counters and AP as JSON here");
  app.add_option("--idle-exit", idle_exit_s, "exit after this many seconds without a frame (0: never)");
  pubsub::TransportOptions transport;
  transport.add_to(app);
  CLI11_PARSE(app, argc, argv);

  auto parsed_mode = ego::parse_mode(mode);
  auto scenario = sim::load_scenario(scenario_name);
  auto model = features::load_feature_model(model_path);
  for (const Status* s : {&parsed_mode.status(), &scenario.status(), &model.status()}) {
    if (!s->is_ok()) {
      spdlog::error("{}", s->message());
      return 2;
    }
  }
  options.mode = *parsed_mode;
  options.grid = config::bev_grid_of(*scenario);
  for (int k = 0; k < scenario->connected().count(); ++k) {
    if (static_cast<uint32_t>(k) != options.ego_id) options.partners.push_back(static_cast<uint32_t>(k));
  }
  options.model = *model;
  for (const std::string& path : partner_model_paths) {
    auto partner = features::load_feature_model(path);
    if (!partner.is_ok()) {
      spdlog::error("--partner-model: {}", partner.status().message());
      return 2;
    }
    options.partner_models.push_back(std::move(partner).value());
  }
  options.fusion.rule = fusion_rule == "evidence_mean" ? ego::FusionRule::kEvidenceMean : ego::FusionRule::kSum;
  if (byte_budget == "auto") options.budget.automatic = true;
  else if (!byte_budget.empty()) options.budget.fixed_bytes = static_cast<std::size_t>(std::stoll(byte_budget));
  options.codec = codec == "fp32"        ? msg::CODEC_FP32
                  : codec == "int8"      ? msg::CODEC_INT8
                  : codec == "projected" ? msg::CODEC_PROJECTED
                                         : msg::CODEC_FP16;
  if (selector == "learned") {
    auto weights = weights_path.empty() ? selection::shipped_selector_weights() : selection::read_selector_weights(weights_path);
    auto mlp = weights.is_ok() ? selection::ActiveMlp::create(*weights) : weights.status();
    if (mlp.is_ok() && mlp->query_dim() != options.model.embedding->rows()) {
      mlp = Status::invalid_argument("selector weights take " + std::to_string(mlp->query_dim()) + "-dimensional queries, the feature model makes " +
                                     std::to_string(options.model.embedding->rows()));
    }
    if (!mlp.is_ok()) {
      spdlog::error("--selector learned: {}", mlp.status().message());
      return 2;
    }
    options.mlp = std::move(mlp).value();
    if (app.count("--eps") == 0 && weights->has_eps()) options.eps = weights->eps();  // the threshold trained with the weights
    // The learned head asks up to 3 partner cameras per cell (the prior 2):
    // chosen on validation seeds 7 and 8 of the intersection (README "Learned selection").
    if (app.count("--max-cameras-per-cell") == 0) options.max_partner_cameras_per_cell = 3;
  }
  auto transport_config = transport.resolve();
  if (!transport_config.is_ok()) {
    spdlog::error("{}", transport_config.status().message());
    return 2;
  }
  auto bus = pubsub::DdsBus::create(pubsub::ego_node_name(options.ego_id), *transport_config);
  if (!bus.is_ok()) {
    spdlog::error("{}", bus.status().to_string());
    return 2;
  }
  auto link_stats = pubsub::LinkStatsPublisher::create(**bus);
  if (link_stats.is_ok()) (*link_stats)->start();
  auto recorder = ego::FrameRecorder::create(recorder_options);
  if (!recorder.is_ok()) {
    spdlog::error("{}", recorder.status().message());
    return 2;
  }
  auto history = std::make_shared<sim::WorldHistory>();
  auto grader = std::make_shared<grading::Grader>(*scenario, options.ego_id, history);
  options.observers = {grader, std::shared_ptr<ego::FrameObserver>(std::move(recorder).value())};
  // Every event and tick runs on one worker thread: the node is single-threaded.
  auto worker = std::make_shared<Worker>();
  options.dispatch = [worker](std::function<void()> f) { worker->post(std::move(f)); };
  auto sensors = sim::make_vehicle_sensors(backbone_kind, onnx_path, *scenario, options.ego_id, history, *model);
  if (!sensors.is_ok()) {
    spdlog::error("{}", sensors.status().message());
    return 2;
  }
  auto node = ego::EgoNode::create(**bus, options, *sensors);
  if (!node.is_ok()) {
    spdlog::error("{}", node.status().message());
    return 2;
  }
  ego::EgoNode* ego = node->get();
  auto feed = sim::WorldFeed::create(**bus, *scenario, options.ego_id, history, [worker, ego](const vehicle::FrameTick& tick) {
    worker->post([ego, tick] { ego->on_frame(tick); });
  });
  if (!feed.is_ok()) {
    spdlog::error("{}", feed.status().message());
    return 2;
  }
  auto paths = pubsub::FramePathReport::create(**bus);  // after the node and the feed: stops first
  if (!paths.is_ok()) {
    spdlog::error("{}", paths.status().message());
    return 2;
  }
  ego->declare_paths(**paths);
  (*feed)->declare_paths(**paths);
  (*paths)->start();
  pubsub::install_stop_handlers();
  spdlog::info("ego up: mode {}, scenario '{}'", mode, scenario->name());
  std::atomic<bool> finished{false};
  std::atomic<uint64_t> frames_done{0};  // written on the worker, read here
  uint64_t last_frames = 0;
  auto last_progress = std::chrono::steady_clock::now();
  while (!pubsub::stop_requested() && !finished) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    worker->post([ego, &finished, &frames_done] {
      ego->tick();
      frames_done = ego->counters().frames;
      if (ego->saw_last_frame() && ego->idle()) finished = true;
    });
    const uint64_t frames = frames_done;
    if (frames != last_frames) {
      last_frames = frames;
      last_progress = std::chrono::steady_clock::now();
    } else if (idle_exit_s > 0 && std::chrono::steady_clock::now() - last_progress > std::chrono::duration<double>(idle_exit_s)) {
      spdlog::warn("ego: no frame for {} s, exiting", idle_exit_s);
      break;
    }
  }
  std::promise<void> drained;
  worker->post([&drained] { drained.set_value(); });
  drained.get_future().wait();
  // The world advances (and ends) on FrameDone: make sure the last one arrived.
  if (Status s = ego->flush(std::chrono::seconds(5)); !s.is_ok()) spdlog::warn("ego: {}", s.message());
  const grading::ApEvaluator& eval = grader->evaluator();
  nlohmann::json stats = {{"mode", mode},
                          {"frames", ego->counters().frames},
                          {"ap50", eval.average_precision(0, grading::Category::kVehicle, false)},
                          {"ap70", eval.average_precision(1, grading::Category::kVehicle, false)},
                          {"ap50_visible", eval.average_precision(0, grading::Category::kVehicle, true)},
                          {"ap70_visible", eval.average_precision(1, grading::Category::kVehicle, true)},
                          {"ap50_pedestrian", eval.average_precision(0, grading::Category::kPedestrian, false)},
                          {"gt_vehicles", eval.ground_truth_count(grading::Category::kVehicle, false)},
                          {"gt_vehicles_visible", eval.ground_truth_count(grading::Category::kVehicle, true)},
                          {"partner_outcomes", ego->counters().partner_outcomes},
                          {"stray_responses", ego->counters().stray_responses},
                          {"bad_agent_timing", ego->counters().bad_agent_timing},
                          {"forged_samples", ego->counters().forged_samples.load()},
                          {"bad_world_states", (*feed)->rejected()},
                          {"handler_exceptions", ego->counters().handler_exceptions.load()},
                          {"ungraded_frames", grader->ungraded_frames()},
                          {"callback_exceptions", (*bus)->callback_exceptions()},
                          {"malformed_samples", pubsub::malformed_samples_total()},
                          {"corrupt_samples", pubsub::corrupt_samples_total()}};
  spdlog::info("ego done: {}", stats.dump());
  // Written whole: a conductor on another host takes the file's existence
  // as "the ego is done".
  if (!stats_path.empty()) {
    if (Status s = write_whole_file(stats_path, stats.dump(2) + "\n"); !s.is_ok()) spdlog::error("ego: {}", s.message());
  }
  if (!transport.traffic_json.empty()) (void)accounting::write_traffic_json((*bus)->meter(), "ego_0", transport.traffic_json);
  return 0;
}
