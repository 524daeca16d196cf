# The partner process: backbones, frame ring, request serving, node wiring.
add_library(actformer_agent STATIC
  camera_features.cpp
  frame_ring.cpp
  simulated_backbone.cpp
  onnx_backbone.cpp
  request_server.cpp
  agent_node.cpp)
target_compile_options(actformer_agent PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_agent PUBLIC actformer_sim ${OpenCV_LIBS})

add_executable(actformer_agent_bin agent_main.cpp)
set_target_properties(actformer_agent_bin PROPERTIES OUTPUT_NAME actformer_agent)
target_compile_options(actformer_agent_bin PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_agent_bin PRIVATE actformer_agent CLI11::CLI11)
