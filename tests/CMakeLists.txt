include(GoogleTest)

# actformer_test(NAME SOURCES... LIBS libs... [TIMEOUT s] [LABEL l] [SERIAL]): a GoogleTest
# executable whose cases ctest runs one by one.
function(actformer_test name)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT;LABEL" "SOURCES;LIBS;DEFINES;DEPENDS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ACTFORMER_WARNINGS})
  target_compile_definitions(${name} PRIVATE ACTFORMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${T_DEFINES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 180)
  endif()
  set(serial FALSE)
  if(T_SERIAL)
    set(serial TRUE)
  endif()
  if(NOT T_LABEL)
    set(T_LABEL default)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${serial} LABELS ${T_LABEL})
endfunction()

# The shared layers (common/): geometry and sampling against OpenCV
# oracles, codecs, accounting, the in-process bus, the vehicle seam. No
# Fast DDS is linked.
actformer_test(actformer_common_tests
  SOURCES common/projection_test.cc common/hit_set_test.cc common/bilinear_sampler_test.cc
          common/geometry_validation_test.cc common/bandwidth_meter_test.cc common/inproc_bus_test.cc
          common/onnx_backbone_test.cc common/shipped_network_test.cc common/network_geometry_test.cc common/hostile_input_test.cc common/faulty_sensor_source_test.cc
          common/copy_filter_test.cc common/codec_test.cc common/frame_ring_test.cc common/vocabulary_test.cc common/feature_model_test.cc common/projection_fit_test.cc common/object_frame_test.cc common/shared_capture_test.cc
  LIBS actformer_vehicle actformer_pubsub_inproc actformer_codec actformer_config ${OpenCV_LIBS})

# The Fast DDS backend: the type objects against the generated ones, the
# bus and security over real Fast DDS (several processes where it
# matters), and the transport fault injector.
actformer_test(actformer_dds_tests
  SOURCES dds/dds_types_test.cc dds/peer_identity_test.cc dds/dds_exchange_test.cc dds/dds_bus_test.cc dds/dds_security_test.cc dds/faults_test.cc
          dds/participant_memory_test.cc
  LIBS actformer_link_check_lib actformer_pubsub_dds
  DEFINES ACTFORMER_LINK_CHECK="$<TARGET_FILE:actformer_link_check>"
  DEPENDS actformer_link_check)

# The simulated world: scenarios, kinematics, renderer, world server.
actformer_test(actformer_sim_tests
  SOURCES sim/scenario_config_test.cc sim/world_test.cc sim/render_test.cc sim/world_server_test.cc sim/evaluation_test.cc
          sim/fault_schedule_test.cc sim/run_folder_test.cc sim/launch_plan_test.cc sim/stage_breakdown_test.cc sim/fit_projection_test.cc sim/start_gate_test.cc
          sim/appearance_test.cc sim/vehicle_roles_test.cc sim/done_tracker_test.cc sim/world_feed_test.cc sim/world_progress_test.cc
  LIBS actformer_grading actformer_launcher actformer_world_server actformer_pubsub_inproc
  DEFINES ACTFORMER_WORLD="$<TARGET_FILE:actformer_world>" ACTFORMER_FIT_PROJECTION="$<TARGET_FILE:actformer_fit_projection>"
  DEPENDS actformer_world actformer_fit_projection)

# The agent node: request serving and the projected codec over the
# in-process bus (no Fast DDS linked)...
actformer_test(actformer_agent_tests
  SOURCES agent/projected_codec_test.cc agent/request_server_test.cc agent/request_queue_test.cc agent/response_parts_test.cc
  LIBS actformer_agent actformer_pubsub_inproc actformer_sim_sensors actformer_scenarios)
# ...and the agent process over real Fast DDS.
actformer_test(actformer_agent_process_tests
  SOURCES agent/agent_process_test.cc
  LIBS actformer_pubsub_dds actformer_process actformer_protocol actformer_sampling actformer_scenarios actformer_sim_world actformer_vehicle
  DEFINES ACTFORMER_AGENT="$<TARGET_FILE:actformer_agent_bin>" ACTFORMER_WORLD="$<TARGET_FILE:actformer_world>"
  DEPENDS actformer_agent_bin actformer_world)

# The ego: selection, fusion, and the protocol over the in-process bus with
# fake sensors (no simulator, no Fast DDS linked).
actformer_test(actformer_ego_tests
  SOURCES ego/selection_test.cc ego/fusion_test.cc ego/ego_protocol_test.cc ego/partner_identity_test.cc ego/stage_times_test.cc ego/byte_budget_test.cc ego/detection_head_test.cc ego/vehicle_footprint_test.cc ego/projected_exchange_test.cc ego/frame_paths_test.cc ego/pose_table_test.cc ego/ego_flags_test.cc
          ego/clock_estimator_test.cc ego/clock_gate_test.cc ego/first_result_per_frame_test.cc ego/age_gate_test.cc ego/reask_test.cc
  LIBS actformer_ego actformer_agent actformer_pubsub_inproc)

# Recordings and the live view: the MCAP writer, reader and merge against a
# parser written from the specification in the test, the run recorder and
# the agent recorder on hand-made frames, the Foxglove WebSocket server
# against a websocketpp client; and the readers we did not write
# (tools/node) on our files and schemas.
actformer_test(actformer_recording_tests
  SOURCES recording/mcap_writer_test.cc recording/mcap_file_walk.cc recording/mcap_file_check.cc recording/run_recorder_test.cc
          recording/mcap_merge_test.cc recording/agent_recorder_test.cc recording/camera_images_test.cc
  LIBS actformer_mcap actformer_run_recording)
add_executable(actformer_write_sample_mcap recording/write_sample_mcap.cpp)
target_include_directories(actformer_write_sample_mcap PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(actformer_write_sample_mcap PRIVATE actformer_mcap protobuf::libprotobuf)
add_library(actformer_ws_test_client STATIC recording/ws_test_client.cc)  # C++17: includes websocketpp
target_include_directories(actformer_ws_test_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(actformer_ws_test_client PRIVATE actformer_websocketpp)
set_target_properties(actformer_ws_test_client PROPERTIES CXX_STANDARD 17)
actformer_test(actformer_foxglove_ws_tests
  SOURCES recording/foxglove_server_test.cc recording/foxglove_protocol_test.cc
  LIBS actformer_foxglove_ws actformer_ws_test_client nlohmann_json::nlohmann_json)
add_executable(actformer_serve_sample_channels recording/serve_sample_channels.cpp)
target_include_directories(actformer_serve_sample_channels PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(actformer_serve_sample_channels PRIVATE actformer_foxglove_ws protobuf::libprotobuf)
add_test(NAME Recording.NodeClientChecksOurLiveView
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording/node_foxglove_ws_checker_test.sh $<TARGET_FILE:actformer_serve_sample_channels>)
set_tests_properties(Recording.NodeClientChecksOurLiveView PROPERTIES TIMEOUT 120)
add_test(NAME Recording.NodeReaderChecksOurMcapFiles
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording/node_mcap_checker_test.sh $<TARGET_FILE:actformer_write_sample_mcap>)
add_test(NAME Recording.SchemasMatchFoxglove COMMAND node ${PROJECT_SOURCE_DIR}/tools/node/check_schemas.mjs ${PROJECT_SOURCE_DIR}/recording/schemas)
set_tests_properties(Recording.NodeReaderChecksOurMcapFiles Recording.SchemasMatchFoxglove PROPERTIES TIMEOUT 120)

# End to end: the launcher over real Fast DDS, alone on the machine.
actformer_test(actformer_e2e_tests
  SOURCES e2e/end_to_end_test.cc e2e/hosts_of_their_own_test.cc e2e/secure_run_test.cc e2e/onnx_run_test.cc e2e/start_gate_test.cc
          e2e/recording_run_test.cc e2e/all_egos_run_test.cc e2e/dataset_replay_test.cc
  LIBS actformer_launcher
  DEFINES ACTFORMER_LAUNCH="$<TARGET_FILE:actformer_launch>" ACTFORMER_RECORDS="$<TARGET_FILE:actformer_records>"
          ACTFORMER_EGO="$<TARGET_FILE:actformer_ego_bin>" ACTFORMER_WORLD="$<TARGET_FILE:actformer_world>"
          ACTFORMER_EXPORT="$<TARGET_FILE:actformer_export>"
  DEPENDS actformer_launch actformer_records actformer_export
  TIMEOUT 400 SERIAL)

# Interop with Cyclone DDS over UDP: a foreign-vendor ego against a real run.
if(ACTFORMER_CYCLONE_FOUND)
  actformer_test(actformer_interop_tests
    SOURCES interop/cyclone_interop_test.cc
    LIBS actformer_pubsub_dds actformer_process actformer_protocol actformer_sampling
    DEFINES ACTFORMER_LAUNCH="$<TARGET_FILE:actformer_launch>" ACTFORMER_CYCLONE_PEER="$<TARGET_FILE:actformer_cyclone_peer>"
    DEPENDS actformer_launch actformer_cyclone_peer
    TIMEOUT 300 SERIAL)
endif()

# A hostile peer against live processes over real Fast DDS, and a world
# restart in the middle of a run.
actformer_test(actformer_hostile_tests
  SOURCES hostile/hostile_peer_test.cc hostile/hostile_messages.cc
  LIBS actformer_config actformer_pubsub_dds actformer_process actformer_protocol actformer_world_server
  DEFINES ACTFORMER_AGENT="$<TARGET_FILE:actformer_agent_bin>" ACTFORMER_EGO="$<TARGET_FILE:actformer_ego_bin>"
          ACTFORMER_WORLD="$<TARGET_FILE:actformer_world>"
  DEPENDS actformer_agent_bin actformer_ego_bin actformer_world
  TIMEOUT 400 SERIAL)

# The fault suite: process, transport and application faults against live
# processes over real Fast DDS (label "faults").
actformer_test(actformer_fault_tests
  SOURCES faults/fault_suite_test.cc faults/link_test.cc
  LIBS actformer_launcher
  DEFINES ACTFORMER_LAUNCH="$<TARGET_FILE:actformer_launch>"
  DEPENDS actformer_launch
  TIMEOUT 300 LABEL faults SERIAL)

# The compose scenarios for real (label "docker"): the image built from
# docker/Dockerfile, intersection in containers against localhost. Skipped
# where no Docker engine can run.
add_test(NAME ComposeScenario.IntersectionMatchesLocalhost
  COMMAND ${PROJECT_SOURCE_DIR}/tests/docker/compose_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(ComposeScenario.IntersectionMatchesLocalhost PROPERTIES
  LABELS docker TIMEOUT 2700 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# Training the selection head: the oracle and simulated training frames,
# and (with libtorch) the trainer on a tiny set. Full training runs by hand
# (scripts/train-selector); the check that it reproduces the shipped
# weights has the label "train" and stays out of CI.
actformer_test(actformer_training_tests
  SOURCES training/pair_oracle_test.cc
  LIBS actformer_training_data)
if(Torch_FOUND)
  actformer_test(actformer_trainer_tests
    SOURCES training/selector_trainer_test.cc
    LIBS actformer_selector_training)
  actformer_test(actformer_learned_selection_tests
    SOURCES training/learned_selection_test.cc
    LIBS actformer_process actformer_config
    DEFINES ACTFORMER_LAUNCH="$<TARGET_FILE:actformer_launch>" ACTFORMER_TRAIN_SELECTOR="$<TARGET_FILE:actformer_train_selector>"
    DEPENDS actformer_launch actformer_train_selector
    TIMEOUT 400 SERIAL)
  # The image backbone: output sizes, OpenCV dnn running the exported ONNX
  # against libtorch, deterministic bytes, and the onnx package's checker.
  if(ONNX_FOUND)
    actformer_test(actformer_backbone_net_tests
      SOURCES training/backbone_net_test.cc training/backbone_trainer_test.cc
      LIBS actformer_backbone_training actformer_vehicle ${ACTFORMER_EXTERNAL_onnx} ${OpenCV_LIBS})
  endif()
  if(ONNX_FOUND)
    add_test(NAME ShippedBackbone.IsReproducedByTheDocumentedCommand
      COMMAND ${PROJECT_SOURCE_DIR}/tests/training/reproduce_backbone.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(ShippedBackbone.IsReproducedByTheDocumentedCommand PROPERTIES LABELS train TIMEOUT 3600 RUN_SERIAL TRUE)
  endif()
  add_test(NAME ShippedWeights.AreReproducedByTheDocumentedCommand
    COMMAND ${PROJECT_SOURCE_DIR}/tests/training/reproduce_weights.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(ShippedWeights.AreReproducedByTheDocumentedCommand PROPERTIES LABELS train TIMEOUT 3600 RUN_SERIAL TRUE)
endif()

# The layering (docs/ARCHITECTURE.md, "Layers"): every #include against the
# layers the build declares, the check against planted violations, and the
# node tests linked without Fast DDS.
add_test(NAME Layers.IncludesFollowTheTable COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers ${PROJECT_BINARY_DIR})
add_test(NAME Layers.CheckCatchesPlantedViolations
  COMMAND ${PROJECT_SOURCE_DIR}/tests/layers/planted_violation_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
add_test(NAME Layers.NodeTestsLinkWithoutFastDds COMMAND ${PROJECT_SOURCE_DIR}/tests/layers/no_fast_dds_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Layers.IncludesFollowTheTable Layers.CheckCatchesPlantedViolations Layers.NodeTestsLinkWithoutFastDds
  PROPERTIES LABELS default TIMEOUT 60)

# The docs' tables name only programs and flags that exist.
add_test(NAME Readme.TablesNameWhatExists COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-readme ${PROJECT_BINARY_DIR})
add_test(NAME Readme.CheckCatchesPlantedErrors
  COMMAND ${PROJECT_SOURCE_DIR}/tests/layers/readme_planted_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Readme.TablesNameWhatExists Readme.CheckCatchesPlantedErrors PROPERTIES LABELS default TIMEOUT 120)

# Recorded datasets (issue 25): the V2X-Sim and OPV2V readers behind the
# sensor seam against the simulator's own render (export, read back,
# bit-identical images), the formats' conventions against oracles written
# from their formulas, and every broken-dataset case refused by name.
actformer_test(actformer_datasets_tests
  SOURCES datasets/handmade_dataset.cc datasets/conventions_test.cc datasets/round_trip_test.cc
          datasets/broken_dataset_test.cc
  LIBS actformer_dataset_export ${OpenCV_LIBS}
  DEFINES ACTFORMER_EXPORT="$<TARGET_FILE:actformer_export>"
  DEPENDS actformer_export)
# end of recorded datasets
