# Google Benchmark drivers (not tests): run them by hand, compare ratios
# measured side by side in one run.
add_executable(bench_hit_set hit_set_bench.cc)
target_include_directories(bench_hit_set PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(bench_hit_set PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_hit_set PRIVATE actformer_geometry benchmark::benchmark)

add_executable(bench_render render_bench.cc)
target_compile_options(bench_render PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_render PRIVATE actformer_sim_sensors actformer_scenarios benchmark::benchmark)

# The shipped ONNX backbone (OpenCV dnn) against the simulated one, per camera, one core.
add_executable(bench_backbone backbone_bench.cc)
target_compile_options(bench_backbone PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_backbone PRIVATE actformer_vehicle actformer_sim_sensors actformer_scenarios benchmark::benchmark)

add_executable(bench_request_serving request_serving_bench.cc)
target_compile_options(bench_request_serving PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_request_serving PRIVATE actformer_agent actformer_features benchmark::benchmark)

add_executable(bench_selection selection_bench.cc)
target_compile_options(bench_selection PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_selection PRIVATE actformer_ego actformer_sim_sensors actformer_scenarios benchmark::benchmark)

# Not Google Benchmark: a driver that runs the system under each fault and
# prints one table row per fault (faults.md).
add_executable(bench_faults fault_bench.cc)
target_compile_options(bench_faults PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_faults PRIVATE actformer_launcher CLI11::CLI11)
add_dependencies(bench_faults actformer_world actformer_agent_bin actformer_ego_bin)

# What recording one camera image costs: downscale and JPEG (recording/run/camera_images.h).
add_executable(bench_recording_images recording_images_bench.cc)
target_compile_options(bench_recording_images PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(bench_recording_images PRIVATE actformer_run_recording actformer_sim_sensors actformer_scenarios benchmark::benchmark)
