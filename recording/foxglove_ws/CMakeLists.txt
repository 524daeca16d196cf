# The live Foxglove WebSocket view of a run (foxglove_server.h, a
# ChannelSink; channel_sink.h is actformer_channels'). websocketpp 0.8.2
# over standalone Asio does not compile as C++20 with GCC 12 (template-id
# constructors), so this layer is built as C++17; its public header
# includes no websocketpp, so its users stay on C++20.
actformer_layer(actformer_foxglove_ws OWNS recording/foxglove_ws
  SOURCES foxglove_server.cpp foxglove_server_io.cpp foxglove_protocol.cpp client_session.cpp
  USES actformer_channels actformer_core
  PRIVATE_EXTERNAL websocketpp nlohmann_json)
set_target_properties(actformer_foxglove_ws PROPERTIES CXX_STANDARD 17)
