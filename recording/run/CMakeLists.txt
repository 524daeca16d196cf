# The ego's finished frames as recording channels (the RunRecorder), a
# partner's own cameras and poses (the AgentRecorder), both written through
# a FrameWriter; a record file's frames as the subset it holds
# (records_to_channels); the flags that open an MCAP file and a live view
# for an ego (recording_flags) and a file for a partner (agent_recording).
actformer_layer(actformer_run_recording OWNS recording/run
  SOURCES frame_names.cpp foxglove_geometry.cpp record_messages.cpp message_channels.cpp bev_grids.cpp camera_images.cpp frame_writer.cpp
          run_recorder.cpp agent_recorder.cpp records_to_channels.cpp recording_sinks.cpp recording_flags.cpp agent_recording.cpp
  USES actformer_ego actformer_recording_schemas actformer_channels actformer_mcap actformer_foxglove_ws actformer_protocol actformer_pubsub
       actformer_config actformer_geometry
  EXTERNAL OpenCV spdlog Eigen CLI11 nlohmann_json)
