# Recordings and the live view of a run. channel_sink.h is what a run
# writes its channels to; mcap/ and foxglove_ws/ are the two sinks (an MCAP
# file, a Foxglove WebSocket server); schemas/ are the message types; run/
# turns the ego's finished frames into those messages.
actformer_layer(actformer_channels OWNS recording/channel_sink.h
  USES actformer_core)
add_subdirectory(schemas)
add_subdirectory(mcap)
add_subdirectory(foxglove_ws)
add_subdirectory(run)
