# Foxglove's message schemas in their Protobuf form (foxglove/*.proto, our
# own copy of the published definitions, checked against @foxglove/schemas
# by Recording.SchemasMatchFoxglove) and our own run statistics
# (actformer/recording/*.proto); protoc output goes to the build tree.
set(SCHEMA_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SCHEMA_PROTOS foxglove/geometry foxglove/CompressedImage foxglove/FrameTransforms foxglove/Grid foxglove/SceneUpdate
                  actformer/recording/run_stats)
set(SCHEMA_SOURCES "")
foreach(proto ${SCHEMA_PROTOS})
  get_filename_component(dir ${proto} DIRECTORY)
  file(MAKE_DIRECTORY ${SCHEMA_OUT}/${dir})
  add_custom_command(
    OUTPUT ${SCHEMA_OUT}/${proto}.pb.h ${SCHEMA_OUT}/${proto}.pb.cc
    COMMAND protobuf::protoc --cpp_out=${SCHEMA_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${proto}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}.proto
    COMMENT "protoc ${proto}.proto")
  list(APPEND SCHEMA_SOURCES ${SCHEMA_OUT}/${proto}.pb.cc)
endforeach()
set_source_files_properties(${SCHEMA_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS -w)
actformer_layer(actformer_recording_schemas OWNS recording/schemas "foxglove/*" "actformer/recording/*"
  SOURCES ${SCHEMA_SOURCES} schema_of.cpp
  USES actformer_channels EXTERNAL protobuf)
target_include_directories(actformer_recording_schemas SYSTEM PUBLIC ${SCHEMA_OUT})
