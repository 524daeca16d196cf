# Training the active-selection head: frames and oracle labels from the
# simulator (no libtorch), and the libtorch trainer (built when Torch is
# found; scripts/debian-packages.txt [train] installs libtorch-dev).
add_library(actformer_training_data STATIC pair_oracle.cpp training_frames.cpp)
target_compile_options(actformer_training_data PRIVATE ${ACTFORMER_WARNINGS})
target_link_libraries(actformer_training_data PUBLIC actformer_grading actformer_sim actformer_ego)

if(Torch_FOUND)
  add_library(actformer_selector_training STATIC selector_net.cpp selector_trainer.cpp)
  target_link_libraries(actformer_selector_training PUBLIC actformer_training_data ${TORCH_LIBRARIES})
  add_executable(actformer_train_selector train_selector_main.cpp)
  target_compile_options(actformer_train_selector PRIVATE ${ACTFORMER_WARNINGS})
  target_link_libraries(actformer_train_selector PRIVATE actformer_selector_training CLI11::CLI11)
else()
  message(STATUS "libtorch not found: actformer_train_selector and its tests are not built")
endif()
