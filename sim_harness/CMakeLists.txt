# The simulator and everything that wires it in: the world, its renderer
# and scenarios, the simulated sensors, grading, the world server, the
# launcher, link_check and the tools (cmake/layers.cmake).

# The built-in scenarios, embedded into the binaries at build time.
file(GLOB SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.pbtxt)
set(SCENARIO_DATA ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_scenarios_data.cpp)
add_custom_command(
  OUTPUT ${SCENARIO_DATA}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${SCENARIO_FILES}" -DOUTPUT=${SCENARIO_DATA}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/embed_scenarios.cmake
  DEPENDS ${SCENARIO_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/embed_scenarios.cmake
  COMMENT "embedding built-in scenarios"
  VERBATIM)
actformer_layer(actformer_scenarios OWNS sim_harness/scenarios
  SOURCES scenarios/builtin_scenarios.cpp ${SCENARIO_DATA}
  USES actformer_config)

actformer_layer(actformer_sim_world OWNS sim_harness/world
  SOURCES world/polyline.cpp world/town.cpp world/world.cpp
  USES actformer_config actformer_geometry actformer_msgs EXTERNAL Eigen)
actformer_layer(actformer_render OWNS sim_harness/render
  SOURCES render/rasterizer.cpp render/appearance.cpp render/scene_renderer.cpp render/camera_effects.cpp
          render/frame_view.cpp
  USES actformer_sim_world EXTERNAL OpenCV)
# The simulated sensors: the world feed and history, the cameras and the
# simulated backbone (it reads ground truth, so it lives here).
actformer_layer(actformer_sim_sensors OWNS sim_harness/sensors
  SOURCES sensors/world_history.cpp sensors/world_feed.cpp sensors/simulated_backbone.cpp
          sensors/simulated_sensors.cpp sensors/vehicle_sensors.cpp sensors/simulated_vehicle.cpp
  USES actformer_render actformer_vehicle actformer_features actformer_pubsub actformer_scenarios EXTERNAL CLI11)
# Grading the ego against ground truth (AP, visibility), wired into the ego process.
actformer_layer(actformer_grading OWNS sim_harness/grading
  SOURCES grading/evaluation.cpp grading/grader.cpp
  USES actformer_sim_sensors actformer_ego EXTERNAL nlohmann_json)

# Recorded datasets as the simulator's stand-in (issue 25): a scene's frames
# for the world server, an agent's recorded cameras for a vehicle process.
actformer_layer(actformer_replay OWNS sim_harness/replay
  SOURCES replay/dataset_flags.cpp replay/dataset_scene.cpp replay/replay_vehicle.cpp replay/scenario_loader.cpp
  USES actformer_datasets actformer_sim_sensors actformer_sim_world actformer_scenarios actformer_config actformer_vehicle
  EXTERNAL CLI11 spdlog)

# The simulator wired to a vehicle's nodes: the ego role and the agent role
# that actformer_ego, actformer_agent and actformer_vehicle run.
actformer_layer(actformer_roles OWNS sim_harness/roles
  SOURCES roles/ego_role.cpp roles/agent_role.cpp
  USES actformer_ego actformer_agent actformer_grading actformer_sim_sensors actformer_run_recording actformer_pubsub_dds actformer_config
  EXTERNAL CLI11 nlohmann_json spdlog)
actformer_program(actformer_vehicle_bin OUTPUT_NAME actformer_vehicle OWNS sim_harness/roles/vehicle_main.cpp
  SOURCES roles/vehicle_main.cpp
  USES actformer_roles actformer_vehicle actformer_replay actformer_pubsub_dds actformer_config EXTERNAL CLI11 spdlog)

actformer_layer(actformer_world_server OWNS sim_harness/world_server
  SOURCES world_server/start_gate.cpp world_server/done_tracker.cpp world_server/world_loop.cpp world_server/world_frames.cpp
          world_server/world_progress.cpp
  USES actformer_pubsub actformer_sim_world actformer_replay actformer_scenarios)
actformer_program(actformer_world OWNS sim_harness/world_server/world_server_main.cpp
  SOURCES world_server/world_server_main.cpp
  USES actformer_world_server actformer_scenarios actformer_pubsub_dds EXTERNAL CLI11)

# link_check: two processes exchange a FeatureResponse of a chosen size over
# Fast DDS and report what the accounting layer counted on each side.
actformer_layer(actformer_link_check_lib OWNS sim_harness/link_check
  SOURCES link_check/link_check.cpp
  USES actformer_pubsub_dds actformer_process EXTERNAL nlohmann_json)
actformer_program(actformer_link_check OWNS sim_harness/link_check/link_check_main.cpp
  SOURCES link_check/link_check_main.cpp
  USES actformer_link_check_lib EXTERNAL CLI11)

actformer_program(actformer_render_frame OWNS sim_harness/tools/render_frame_main.cpp
  SOURCES tools/render_frame_main.cpp
  USES actformer_sim_sensors actformer_scenarios EXTERNAL CLI11)
actformer_program(actformer_fit_projection OWNS sim_harness/tools/fit_projection_main.cpp
  SOURCES tools/fit_projection_main.cpp
  USES actformer_sim_sensors actformer_scenarios EXTERNAL CLI11)

# The launcher: the main job (world + ego + agents on localhost, all modes, summary).
actformer_layer(actformer_launcher OWNS sim_harness/launcher
  SOURCES launcher/launcher.cpp launcher/attached_run.cpp launcher/child_commands.cpp launcher/progress_watch.cpp
          launcher/child_set.cpp launcher/fault_schedule.cpp launcher/fault_runner.cpp launcher/fault_report.cpp
          launcher/run_summary.cpp launcher/sweep_report.cpp launcher/stage_breakdown.cpp launcher/run_folder.cpp
          launcher/launch_plan.cpp launcher/plan_runner.cpp launcher/vehicle_roles.cpp launcher/summary_files.cpp launcher/recording_merge.cpp
  USES actformer_scenarios actformer_process actformer_pubsub_dds actformer_config actformer_codec actformer_replay actformer_mcap
  EXTERNAL nlohmann_json CLI11)
actformer_program(actformer_launch OWNS sim_harness/launcher/launcher_main.cpp
  SOURCES launcher/launcher_main.cpp
  USES actformer_launcher actformer_replay EXTERNAL CLI11)
add_dependencies(actformer_launch actformer_world actformer_agent_bin actformer_ego_bin actformer_vehicle_bin)
