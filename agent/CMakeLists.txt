# The partner: request serving and the node logic, on the neutral Bus (no
# simulator, no Fast DDS); main() wires the simulator and DDS in.
actformer_layer(actformer_agent OWNS agent
  SOURCES request_server.cpp response_parts.cpp request_queue.cpp agent_node.cpp agent_flags.cpp agent_run.cpp
  USES actformer_vehicle actformer_pubsub actformer_protocol actformer_codec actformer_sampling EXTERNAL CLI11 nlohmann_json)

actformer_program(actformer_agent_bin OUTPUT_NAME actformer_agent OWNS agent/agent_main.cpp
  SOURCES agent_main.cpp
  USES actformer_roles actformer_agent actformer_replay actformer_pubsub_dds EXTERNAL CLI11 spdlog)
