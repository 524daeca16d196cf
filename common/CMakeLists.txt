# Geometry, sampling, accounting and the pub/sub layer shared by all processes.
add_library(actformer_common STATIC
  core/status.cpp
  core/whole_file.cpp
  geometry/rigid_transform.cpp
  geometry/pinhole_camera.cpp
  geometry/bev_grid.cpp
  geometry/projection.cpp
  geometry/hit_set.cpp
  geometry/frustum_rows.cpp
  sampling/bilinear_sampler.cpp
  sampling/pillar_samples.cpp
  codec/mask_codec.cpp
  codec/feature_codec.cpp
  codec/projection.cpp
  protocol/messages_io.cpp
  accounting/wire_model.cpp
  accounting/bandwidth_meter.cpp
  accounting/traffic_report.cpp
  pubsub/bus.cpp
  pubsub/messages.cpp
  pubsub/link_stats_publisher.cpp
  pubsub/frame_path_report.cpp
  pubsub/inproc/inproc_bus.cpp
  pubsub/dds/transport_config.cpp
  pubsub/dds/dds_profiles.cpp
  pubsub/dds/dds_bus.cpp
  pubsub/dds/peer_identity.cpp
  pubsub/dds/transport_cli.cpp
  pubsub/faults/fault_spec.cpp
  pubsub/faults/fault_injector.cpp
  pubsub/faults/rtps_payload.cpp
  pubsub/faults/rtps_sender.cpp
  pubsub/faults/fault_transport.cpp
  process/child_process.cpp
)
target_include_directories(actformer_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_common PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_common
  PUBLIC actformer_msgs Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog CLI11::CLI11 Threads::Threads
  PRIVATE fastrtps OpenSSL::Crypto ZLIB::ZLIB)
add_subdirectory(config)

# The vehicle seam both nodes use: feature frames, the frame ring, sensor
# sources, backbones on camera images (ONNX through OpenCV's dnn).
add_library(actformer_vehicle STATIC
  vehicle/camera_features.cpp
  vehicle/frame_ring.cpp
  vehicle/backbone_sensor_source.cpp
  vehicle/faulty_sensor_source.cpp
  vehicle/onnx_backbone.cpp)
target_compile_options(actformer_vehicle PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_vehicle PUBLIC actformer_common ${OpenCV_LIBS})
