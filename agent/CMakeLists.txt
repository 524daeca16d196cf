# The partner: request serving and the node logic (no simulator); main() wires
# the simulator in.
add_library(actformer_agent STATIC
  request_server.cpp
  agent_node.cpp)
target_compile_options(actformer_agent PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_agent PUBLIC actformer_vehicle actformer_config)

add_executable(actformer_agent_bin agent_main.cpp)
set_target_properties(actformer_agent_bin PROPERTIES OUTPUT_NAME actformer_agent)
target_compile_options(actformer_agent_bin PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_agent_bin PRIVATE actformer_agent actformer_sim CLI11::CLI11)
