# Recorded datasets (docs/DATASETS.md): V2X-Sim 2.0 and OPV2V read behind the
# sensor seam (vehicle::CameraSource) and written from the simulator
# (actformer_export). The layers are declared as in cmake/layers.cmake.

# yaml-cpp (Debian's libyaml-cpp-dev), for OPV2V's per-frame YAML files. Its
# imported target is made global so the tests and fuzzers that link the
# readers from other folders see it.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp)
  set_target_properties(yaml-cpp PROPERTIES IMPORTED_GLOBAL TRUE)
  set(ACTFORMER_EXTERNAL_yaml_cpp yaml-cpp)
else()
  set_target_properties(yaml-cpp::yaml-cpp PROPERTIES IMPORTED_GLOBAL TRUE)
  set(ACTFORMER_EXTERNAL_yaml_cpp yaml-cpp::yaml-cpp)
endif()

# The readers and writers of both formats, with no simulator in them.
actformer_layer(actformer_datasets OWNS datasets
  SOURCES dataset_format.cpp recorded_dataset.cpp box_class.cpp nuscenes_math.cpp carla_math.cpp json_fields.cpp
          nuscenes_tables.cpp v2x_sim_index.cpp v2x_sim_dataset.cpp image_file.cpp text_file.cpp opv2v_frame.cpp
          opv2v_dataset.cpp recorded_camera_source.cpp open_dataset.cpp v2x_sim_writer.cpp opv2v_writer.cpp
  USES actformer_vehicle actformer_geometry actformer_core
  EXTERNAL nlohmann_json OpenCV Eigen
  PRIVATE_EXTERNAL yaml_cpp)

# Exports from the simulator: the world and the renderer the vehicles use,
# written through the writers above.
actformer_layer(actformer_dataset_export OWNS datasets/export
  SOURCES export/scenario_export.cpp
  USES actformer_datasets actformer_sim_sensors actformer_scenarios)
actformer_program(actformer_export OWNS datasets/export/export_main.cpp
  SOURCES export/export_main.cpp
  USES actformer_dataset_export EXTERNAL CLI11 spdlog)
actformer_program(actformer_dataset_check OWNS datasets/dataset_check_main.cpp
  SOURCES dataset_check_main.cpp
  USES actformer_datasets EXTERNAL CLI11 spdlog)
