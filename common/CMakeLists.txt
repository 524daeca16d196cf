# The layers every process shares, bottom up (cmake/layers.cmake; the table
# in docs/ARCHITECTURE.md is this file).
actformer_layer(actformer_core OWNS common/core
  SOURCES core/status.cpp core/whole_file.cpp core/comma_list.cpp core/frame_allocator.cpp core/idle_thread.cpp
  EXTERNAL spdlog threads)
actformer_layer(actformer_geometry OWNS common/geometry
  SOURCES geometry/rigid_transform.cpp geometry/pinhole_camera.cpp geometry/bev_grid.cpp geometry/projection.cpp
          geometry/hit_set.cpp geometry/frustum_rows.cpp
  USES actformer_core EXTERNAL Eigen)
actformer_layer(actformer_sampling OWNS common/sampling
  SOURCES sampling/bilinear_sampler.cpp sampling/pillar_samples.cpp
  USES actformer_geometry)
actformer_layer(actformer_codec OWNS common/codec
  SOURCES codec/mask_codec.cpp codec/feature_codec.cpp codec/projection.cpp codec/codec_names.cpp
  USES actformer_core actformer_msgs EXTERNAL Eigen)
actformer_layer(actformer_protocol OWNS common/protocol
  SOURCES protocol/messages_io.cpp
  USES actformer_codec actformer_geometry actformer_msgs)
actformer_layer(actformer_accounting OWNS common/accounting
  SOURCES accounting/wire_model.cpp accounting/bandwidth_meter.cpp accounting/traffic_report.cpp
  USES actformer_core EXTERNAL nlohmann_json)
# The neutral pub/sub layer: the Bus, the topics and their types, the
# node-side helpers. No Fast DDS: the backend is pubsub_dds.
actformer_layer(actformer_pubsub OWNS common/pubsub
  SOURCES pubsub/bus.cpp pubsub/copy_filter.cpp pubsub/messages.cpp pubsub/payload_crc.cpp pubsub/link_stats_publisher.cpp
          pubsub/frame_path_report.cpp
  USES actformer_core actformer_accounting actformer_msgs PRIVATE_EXTERNAL zlib)
actformer_layer(actformer_pubsub_inproc OWNS common/pubsub/inproc
  SOURCES pubsub/inproc/inproc_bus.cpp
  USES actformer_pubsub)
actformer_layer(actformer_faults OWNS common/pubsub/faults
  SOURCES pubsub/faults/fault_spec.cpp pubsub/faults/fault_injector.cpp pubsub/faults/rtps_payload.cpp
          pubsub/faults/rtps_sender.cpp pubsub/faults/fault_transport.cpp
  USES actformer_core EXTERNAL fastrtps)
# Fast DDS: the one place every transport, QoS and security setting lives.
actformer_layer(actformer_pubsub_dds OWNS common/pubsub/dds
  SOURCES pubsub/dds/dds_types.cpp pubsub/dds/transport_config.cpp pubsub/dds/dds_profiles.cpp pubsub/dds/dds_bus.cpp
          pubsub/dds/peer_identity.cpp pubsub/dds/transport_cli.cpp pubsub/dds/dds_node.cpp
  USES actformer_pubsub actformer_faults actformer_msgs_dds EXTERNAL fastrtps CLI11 PRIVATE_EXTERNAL openssl)
actformer_layer(actformer_process OWNS common/process
  SOURCES process/child_process.cpp
  USES actformer_core)

# Scenario, feature-model, selector and record schemas (Protobuf); protoc
# output goes to the build tree.
set(PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/actformer/config)
file(MAKE_DIRECTORY ${PROTO_OUT})
set(PROTO_SOURCES "")
foreach(proto scenario model selector record)
  add_custom_command(
    OUTPUT ${PROTO_OUT}/${proto}.pb.h ${PROTO_OUT}/${proto}.pb.cc
    COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR}/config
            ${CMAKE_CURRENT_SOURCE_DIR}/config/${proto}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/${proto}.proto
    COMMENT "protoc ${proto}.proto")
  list(APPEND PROTO_SOURCES ${PROTO_OUT}/${proto}.pb.cc)
endforeach()
# Generated protobuf sources define the same file-local names: never one unity unit.
set_source_files_properties(${PROTO_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS -w)
actformer_layer(actformer_config OWNS common/config "actformer/config/*"
  SOURCES ${PROTO_SOURCES} config/scenario_loader.cpp config/config_file.cpp config/record_io.cpp config/vocabulary.cpp
  USES actformer_core actformer_geometry EXTERNAL protobuf CLI11)
target_include_directories(actformer_config SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

actformer_layer(actformer_features OWNS common/features
  SOURCES features/feature_model.cpp features/projection_fit.cpp features/object_frame.cpp
  USES actformer_config actformer_geometry actformer_core EXTERNAL Eigen)

# Shipped files (models/), embedded: embed_bytes(OUT_VAR INPUT NAMESPACE FUNCTION)
# defines `const std::string& NAMESPACE::FUNCTION()` in a generated source.
function(embed_bytes out_var input namespace function)
  set(cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/${function}.cpp)
  add_custom_command(
    OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${cpp} -DNAMESPACE=${namespace} -DFUNCTION=${function}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_bytes.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/cmake/embed_bytes.cmake
    COMMENT "embedding ${input}"
    VERBATIM)
  set_source_files_properties(${cpp} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  set(${out_var} ${cpp} PARENT_SCOPE)
endfunction()

# The shipped selection-head weights (models/selector.pb).
embed_bytes(SHIPPED_WEIGHTS_CPP ${PROJECT_SOURCE_DIR}/models/selector.pb actformer::selection shipped_selector_bytes)
actformer_layer(actformer_selection OWNS common/selection
  SOURCES selection/active_mlp.cpp selection/selector_weights.cpp ${SHIPPED_WEIGHTS_CPP}
  USES actformer_config actformer_core EXTERNAL Eigen)

# The vehicle seam both nodes use: feature frames, the frame ring, sensor
# sources, backbones on camera images (ONNX through OpenCV's dnn).
# The shipped image backbone (models/backbone.onnx and its feature model
# models/backbone.pbtxt, from scripts/train-backbone).
embed_bytes(SHIPPED_NETWORK_CPP ${PROJECT_SOURCE_DIR}/models/backbone.onnx actformer::vehicle shipped_network_onnx)
embed_bytes(SHIPPED_NETWORK_MODEL_CPP ${PROJECT_SOURCE_DIR}/models/backbone.pbtxt actformer::vehicle shipped_network_model)
actformer_layer(actformer_vehicle OWNS common/vehicle
  SOURCES vehicle/camera_features.cpp vehicle/frame_ring.cpp vehicle/backbone_sensor_source.cpp
          vehicle/faulty_sensor_source.cpp vehicle/vehicle_clock.cpp vehicle/onnx_backbone.cpp vehicle/network_geometry.cpp vehicle/shipped_network.cpp vehicle/backbone_choice.cpp vehicle/shared_capture.cpp
          ${SHIPPED_NETWORK_CPP} ${SHIPPED_NETWORK_MODEL_CPP}
  USES actformer_core actformer_geometry actformer_sampling actformer_features actformer_config EXTERNAL OpenCV)
