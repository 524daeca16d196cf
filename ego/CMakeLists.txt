# The ego: selection, protocol, PSA fusion, detection head, evaluation, records.
add_library(actformer_ego STATIC
  bev_box.cpp
  selection.cpp
  psa_fusion.cpp
  detection_head.cpp
  evaluation.cpp
  pictures.cpp
  ego_node.cpp)
target_compile_options(actformer_ego PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_ego PUBLIC actformer_agent)

add_executable(actformer_ego_bin ego_main.cpp)
set_target_properties(actformer_ego_bin PROPERTIES OUTPUT_NAME actformer_ego)
target_compile_options(actformer_ego_bin PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_ego_bin PRIVATE actformer_ego CLI11::CLI11)

add_executable(actformer_records records_main.cpp)
target_compile_options(actformer_records PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_records PRIVATE actformer_config CLI11::CLI11)
