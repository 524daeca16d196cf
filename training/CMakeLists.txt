# Training the active-selection head: frames and oracle labels from the
# simulator (no libtorch), and the libtorch trainer (built when Torch is
# found; scripts/debian-packages.txt [train] installs libtorch-dev).
actformer_layer(actformer_training_data OWNS "training/pair_oracle.*" "training/training_frames.*"
  SOURCES pair_oracle.cpp training_frames.cpp
  USES actformer_grading actformer_scenarios)

if(Torch_FOUND)
  actformer_layer(actformer_selector_training OWNS "training/selector_net.*" "training/selector_trainer.*"
    SOURCES selector_net.cpp selector_trainer.cpp
    USES actformer_training_data EXTERNAL torch)
  actformer_program(actformer_train_selector OWNS training/train_selector_main.cpp
    SOURCES train_selector_main.cpp
    USES actformer_selector_training EXTERNAL CLI11)
else()
  message(STATUS "libtorch not found: actformer_train_selector and its tests are not built")
endif()
