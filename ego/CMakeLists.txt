# The ego: selection, protocol, PSA fusion, detection head, records and
# pictures (no simulator, no ground truth); main() wires the simulator and
# the grader in.
add_library(actformer_ego STATIC
  bev_box.cpp
  selection.cpp
  byte_budget.cpp
  psa_fusion.cpp
  detection_head.cpp
  pictures.cpp
  pose_table.cpp
  response_decoder.cpp
  camera_sampling.cpp
  frame_outputs.cpp
  frame_recorder.cpp
  ego_node.cpp
  mode.cpp)
target_compile_options(actformer_ego PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_ego PUBLIC actformer_vehicle actformer_config ${OpenCV_LIBS})

add_executable(actformer_ego_bin ego_main.cpp)
set_target_properties(actformer_ego_bin PROPERTIES OUTPUT_NAME actformer_ego)
target_compile_options(actformer_ego_bin PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_ego_bin PRIVATE actformer_ego actformer_grading CLI11::CLI11)

add_executable(actformer_records records_main.cpp)
target_compile_options(actformer_records PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_records PRIVATE actformer_config CLI11::CLI11)
