# link_check: two processes exchange a FeatureResponse of a chosen size over
# Fast DDS and report what the accounting layer counted on each side.
add_library(actformer_link_check_lib STATIC link_check/link_check.cpp)
target_compile_options(actformer_link_check_lib PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_link_check_lib PUBLIC actformer_common)

add_executable(actformer_link_check link_check/link_check_main.cpp)
target_compile_options(actformer_link_check PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_link_check PRIVATE actformer_link_check_lib CLI11::CLI11)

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

# The simulated world and its renderer (used by the world server, the agents
# and the tools).
add_library(actformer_sim STATIC
  scenarios/builtin_scenarios.cpp
  ${SCENARIO_DATA}
  world/polyline.cpp
  world/town.cpp
  world/world.cpp
  render/rasterizer.cpp
  render/scene_renderer.cpp
  render/frame_view.cpp
  sensors/world_history.cpp
  sensors/world_feed.cpp
  world_server/start_gate.cpp
  sensors/simulated_backbone.cpp
  sensors/simulated_sensors.cpp
  sensors/vehicle_sensors.cpp)
target_compile_options(actformer_sim PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_sim PUBLIC actformer_config actformer_vehicle actformer_common ${OpenCV_LIBS})

# Grading the ego against ground truth (AP, visibility), wired into the ego process.
add_library(actformer_grading STATIC grading/evaluation.cpp grading/grader.cpp)
target_compile_options(actformer_grading PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_grading PUBLIC actformer_sim actformer_ego)

add_executable(actformer_world world_server/world_server_main.cpp)
target_compile_options(actformer_world PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_world PRIVATE actformer_sim CLI11::CLI11)

add_executable(actformer_render_frame tools/render_frame_main.cpp)
target_compile_options(actformer_render_frame PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_render_frame PRIVATE actformer_sim CLI11::CLI11)
add_executable(actformer_fit_projection tools/fit_projection_main.cpp)
target_compile_options(actformer_fit_projection PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_fit_projection PRIVATE actformer_sim CLI11::CLI11)

# The launcher: the main job (world + ego + agents on localhost, all modes, summary).
add_library(actformer_launcher STATIC launcher/launcher.cpp launcher/attached_run.cpp launcher/child_commands.cpp launcher/progress_watch.cpp launcher/child_set.cpp launcher/fault_schedule.cpp launcher/fault_runner.cpp launcher/fault_report.cpp
  launcher/run_summary.cpp launcher/sweep_report.cpp launcher/stage_breakdown.cpp)
target_compile_options(actformer_launcher PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_launcher PUBLIC actformer_sim)
add_executable(actformer_launch launcher/launcher_main.cpp)
target_compile_options(actformer_launch PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_launch PRIVATE actformer_launcher CLI11::CLI11)
add_dependencies(actformer_launch actformer_world actformer_agent_bin actformer_ego_bin)
