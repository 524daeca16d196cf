# libFuzzer targets, each with a seed corpus of real messages written by
# fuzz_make_seeds. Configure with clang and the sanitizers, as
# scripts/sanitize does:
#   CXX=clang++ cmake -DACTFORMER_FUZZ=ON -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fsanitize=fuzzer-no-link" ...
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ACTFORMER_FUZZ needs clang (libFuzzer)")
endif()

set(ACTFORMER_FUZZ_TARGETS "" CACHE INTERNAL "")
function(actformer_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name}_fuzz PRIVATE ${ACTFORMER_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  set(ACTFORMER_FUZZ_TARGETS ${ACTFORMER_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

actformer_fuzzer(mask_decoder LIBS actformer_codec)
actformer_fuzzer(feature_decoder LIBS actformer_codec actformer_pubsub)
actformer_fuzzer(support_pixels LIBS actformer_sampling)
actformer_fuzzer(query_request LIBS actformer_agent actformer_ego actformer_pubsub_inproc)
actformer_fuzzer(feature_response LIBS actformer_ego)
actformer_fuzzer(agent_pose LIBS actformer_ego actformer_pubsub_inproc)
actformer_fuzzer(world_state LIBS actformer_sim_sensors actformer_scenarios actformer_ego actformer_pubsub_inproc)
actformer_fuzzer(node_ready LIBS actformer_world_server)
actformer_fuzzer(scenario_text LIBS actformer_config)
actformer_fuzzer(foxglove_request LIBS actformer_foxglove_ws)
# The recorded datasets' readers (datasets/): V2X-Sim's tables, one OPV2V frame file.
actformer_fuzzer(v2x_sim_tables LIBS actformer_datasets)
actformer_fuzzer(opv2v_frame LIBS actformer_datasets)

add_executable(fuzz_make_seeds make_seeds.cc dataset_seeds.cc)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fuzz_make_seeds PRIVATE ACTFORMER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_make_seeds PRIVATE actformer_agent actformer_ego actformer_sim_sensors actformer_scenarios actformer_pubsub_inproc
                      actformer_datasets)
add_custom_target(fuzzers DEPENDS fuzz_make_seeds)
foreach(t ${ACTFORMER_FUZZ_TARGETS})
  add_dependencies(fuzzers ${t}_fuzz)
endforeach()
