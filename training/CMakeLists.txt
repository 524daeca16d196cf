# Training the active-selection head: frames and oracle labels from the
# simulator (no libtorch), and the libtorch trainer (built when Torch is
# found; scripts/debian-packages.txt [train] installs libtorch-dev).
actformer_layer(actformer_training_data OWNS "training/pair_oracle.*" "training/training_frames.*" "training/backbone_samples.*"
  SOURCES pair_oracle.cpp training_frames.cpp backbone_samples.cpp
  USES actformer_grading actformer_scenarios)

if(Torch_FOUND)
  actformer_layer(actformer_selector_training OWNS "training/selector_net.*" "training/selector_trainer.*"
    SOURCES selector_net.cpp selector_trainer.cpp
    USES actformer_training_data EXTERNAL torch)
  actformer_program(actformer_train_selector OWNS training/train_selector_main.cpp
    SOURCES train_selector_main.cpp
    USES actformer_selector_training EXTERNAL CLI11)
  # The image backbone (training/backbone_net.h) and its ONNX export, which
  # writes ONNX's protobuf classes (libonnx-dev, scripts/debian-packages.txt [train]).
  if(ONNX_FOUND)
    actformer_layer(actformer_backbone_training OWNS "training/backbone_net.*" "training/onnx_export.*" "training/backbone_trainer.*" "training/backbone_loss.*"
      SOURCES backbone_net.cpp onnx_export.cpp backbone_trainer.cpp backbone_loss.cpp
      USES actformer_training_data actformer_vehicle actformer_core EXTERNAL torch PRIVATE_EXTERNAL onnx protobuf)
    actformer_program(actformer_train_backbone OWNS training/train_backbone_main.cpp
      SOURCES train_backbone_main.cpp
      USES actformer_backbone_training actformer_features EXTERNAL CLI11 protobuf)
  else()
    message(STATUS "ONNX not found: actformer_backbone_training and its tests are not built")
  endif()
else()
  message(STATUS "libtorch not found: actformer_train_selector and its tests are not built")
endif()
