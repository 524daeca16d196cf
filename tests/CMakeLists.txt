include(GoogleTest)

# Unit tests: geometry and sampling against OpenCV oracles, accounting, the
# in-process bus.
add_executable(actformer_unit_tests
  unit/projection_test.cc
  unit/hit_set_test.cc
  unit/bilinear_sampler_test.cc
  unit/geometry_validation_test.cc
  unit/bandwidth_meter_test.cc
  unit/inproc_bus_test.cc)
target_include_directories(actformer_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_unit_tests PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_unit_tests PRIVATE actformer_common ${OpenCV_LIBS} GTest::gtest_main fastrtps)
gtest_discover_tests(actformer_unit_tests DISCOVERY_TIMEOUT 60)

# Integration tests over real Fast DDS (several processes where it matters).
add_executable(actformer_dds_tests
  integration/dds_exchange_test.cc
  integration/dds_bus_test.cc)
target_include_directories(actformer_dds_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_dds_tests PRIVATE ${ACTFORMER_WARNINGS})
target_compile_definitions(actformer_dds_tests PRIVATE ACTFORMER_LINK_CHECK="$<TARGET_FILE:actformer_link_check>")
target_link_libraries(actformer_dds_tests PRIVATE actformer_link_check_lib GTest::gtest_main fastrtps)
add_dependencies(actformer_dds_tests actformer_link_check)
gtest_discover_tests(actformer_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# The simulated world: scenarios, kinematics, renderer, world server.
add_executable(actformer_sim_tests
  sim/scenario_config_test.cc
  sim/world_test.cc
  sim/render_test.cc
  sim/world_server_test.cc)
target_include_directories(actformer_sim_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_sim_tests PRIVATE ${ACTFORMER_WARNINGS})
target_compile_definitions(actformer_sim_tests PRIVATE ACTFORMER_WORLD="$<TARGET_FILE:actformer_world>")
target_link_libraries(actformer_sim_tests PRIVATE actformer_sim GTest::gtest_main fastrtps)
add_dependencies(actformer_sim_tests actformer_world)
gtest_discover_tests(actformer_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# The agent: codecs, request serving over the in-process bus, backbones,
# and the agent process over real Fast DDS.
add_executable(actformer_agent_tests
  agent/codec_test.cc
  agent/request_server_test.cc
  agent/onnx_backbone_test.cc
  agent/agent_process_test.cc)
target_include_directories(actformer_agent_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_agent_tests PRIVATE ${ACTFORMER_WARNINGS})
target_compile_definitions(actformer_agent_tests PRIVATE ACTFORMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ACTFORMER_AGENT="$<TARGET_FILE:actformer_agent_bin>" ACTFORMER_WORLD="$<TARGET_FILE:actformer_world>")
target_link_libraries(actformer_agent_tests PRIVATE actformer_agent GTest::gtest_main fastrtps)
add_dependencies(actformer_agent_tests actformer_agent_bin actformer_world)
gtest_discover_tests(actformer_agent_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# The ego: selection, fusion, evaluation, and the protocol over the in-process bus.
add_executable(actformer_ego_tests
  ego/selection_test.cc
  ego/fusion_eval_test.cc
  ego/ego_protocol_test.cc)
target_include_directories(actformer_ego_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_ego_tests PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_ego_tests PRIVATE actformer_ego GTest::gtest_main)
gtest_discover_tests(actformer_ego_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# End to end: the launcher over real Fast DDS.
add_executable(actformer_e2e_tests e2e/end_to_end_test.cc)
target_include_directories(actformer_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(actformer_e2e_tests PRIVATE ${ACTFORMER_WARNINGS})
target_compile_definitions(actformer_e2e_tests PRIVATE ACTFORMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ACTFORMER_LAUNCH="$<TARGET_FILE:actformer_launch>")
target_link_libraries(actformer_e2e_tests PRIVATE actformer_common GTest::gtest_main)
add_dependencies(actformer_e2e_tests actformer_launch)
gtest_discover_tests(actformer_e2e_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
