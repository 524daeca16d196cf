# Scenario configs (Protobuf); protoc output goes to the build tree.
set(PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/actformer/config)
file(MAKE_DIRECTORY ${PROTO_OUT})
add_custom_command(
  OUTPUT ${PROTO_OUT}/scenario.pb.h ${PROTO_OUT}/scenario.pb.cc
  COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/scenario.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario.proto
  COMMENT "protoc scenario.proto")

add_library(actformer_config STATIC ${PROTO_OUT}/scenario.pb.cc scenario_loader.cpp)
target_include_directories(actformer_config SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(actformer_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(actformer_config PUBLIC protobuf::libprotobuf actformer_common)
