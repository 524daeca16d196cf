# Scenario and feature-model configs (Protobuf); protoc output goes to the build tree.
set(PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/actformer/config)
file(MAKE_DIRECTORY ${PROTO_OUT})
set(PROTO_SOURCES "")
foreach(proto scenario model selector record)
  add_custom_command(
    OUTPUT ${PROTO_OUT}/${proto}.pb.h ${PROTO_OUT}/${proto}.pb.cc
    COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${proto}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}.proto
    COMMENT "protoc ${proto}.proto")
  list(APPEND PROTO_SOURCES ${PROTO_OUT}/${proto}.pb.cc)
endforeach()

# The shipped selection-head weights (models/selector.pb), embedded.
set(SHIPPED_WEIGHTS ${PROJECT_SOURCE_DIR}/models/selector.pb)
set(SHIPPED_WEIGHTS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_selector_data.cpp)
add_custom_command(
  OUTPUT ${SHIPPED_WEIGHTS_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SHIPPED_WEIGHTS} -DOUTPUT=${SHIPPED_WEIGHTS_CPP} -P ${PROJECT_SOURCE_DIR}/common/selection/embed_weights.cmake
  DEPENDS ${SHIPPED_WEIGHTS} ${PROJECT_SOURCE_DIR}/common/selection/embed_weights.cmake
  COMMENT "embedding the shipped selector weights"
  VERBATIM)
set_source_files_properties(${SHIPPED_WEIGHTS_CPP} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_library(actformer_config STATIC ${PROTO_SOURCES} scenario_loader.cpp config_file.cpp record_io.cpp ../features/feature_model.cpp
  ../selection/active_mlp.cpp ../selection/selector_weights.cpp ${SHIPPED_WEIGHTS_CPP})
# Generated protobuf sources define the same file-local names: never one unity unit.
set_source_files_properties(${PROTO_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(actformer_config SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(actformer_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(actformer_config PUBLIC protobuf::libprotobuf actformer_common)
