# The ego: selection, protocol, PSA fusion, detection head, records and
# pictures, on the neutral Bus (no simulator, no ground truth, no Fast DDS);
# main() wires the simulator, the grader and DDS in.
actformer_layer(actformer_ego OWNS ego
  SOURCES bev_box.cpp selection.cpp byte_budget.cpp psa_fusion.cpp detection_head.cpp vehicle_footprint.cpp pictures.cpp pose_table.cpp clock_estimator.cpp
          first_result_per_frame.cpp age_gate.cpp advertised_model.cpp
          response_decoder.cpp partner_answer.cpp reask_policy.cpp camera_sampling.cpp frame_outputs.cpp frame_recorder.cpp ego_node.cpp ego_answers.cpp
          selector_choice.cpp ego_flags.cpp ego_run.cpp
  USES actformer_vehicle actformer_pubsub actformer_protocol actformer_codec actformer_sampling actformer_selection
       actformer_features actformer_config
  EXTERNAL OpenCV nlohmann_json CLI11)

actformer_program(actformer_ego_bin OUTPUT_NAME actformer_ego OWNS ego/ego_main.cpp
  SOURCES ego_main.cpp
  USES actformer_roles actformer_ego actformer_replay actformer_pubsub_dds actformer_config EXTERNAL CLI11 spdlog)

actformer_program(actformer_records OWNS ego/records_main.cpp
  SOURCES records_main.cpp
  USES actformer_config actformer_run_recording actformer_mcap EXTERNAL CLI11)
