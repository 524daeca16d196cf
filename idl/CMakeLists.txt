# The DDS topic types. fastddsgen generates their C++ into the build tree at build
# time; nothing generated is committed.
set(ACTFORMER_IDLS common_types world_state agent_pose query detections link_stats node_ready)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/actformer/msg)

set(TYPE_SOURCES "")
set(DDS_SOURCES "")
set(ALL_IDL_FILES "")
foreach(idl ${ACTFORMER_IDLS})
  list(APPEND ALL_IDL_FILES ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl)
endforeach()

foreach(idl ${ACTFORMER_IDLS})
  set(outputs ${GEN_DIR}/${idl}.h ${GEN_DIR}/${idl}.cxx
              ${GEN_DIR}/${idl}PubSubTypes.h ${GEN_DIR}/${idl}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
    COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl
    DEPENDS ${ALL_IDL_FILES}
    COMMENT "fastddsgen ${idl}.idl"
    VERBATIM)
  list(APPEND TYPE_SOURCES ${GEN_DIR}/${idl}.cxx)
  list(APPEND DDS_SOURCES ${GEN_DIR}/${idl}PubSubTypes.cxx)
endforeach()

# Two layers: the message types (Fast CDR only, what nodes use) and their
# Fast DDS type support (only the DDS backend uses it).
actformer_layer(actformer_msgs OWNS "actformer/msg/*" SOURCES ${TYPE_SOURCES} EXTERNAL fastcdr)
actformer_layer(actformer_msgs_dds OWNS "actformer/msg/*PubSubTypes.h" SOURCES ${DDS_SOURCES}
  USES actformer_msgs EXTERNAL fastrtps)
foreach(target actformer_msgs actformer_msgs_dds)
  # Consumers include "actformer/msg/query.h"; the generated files include
  # each other by bare name, hence both directories.
  target_include_directories(${target} SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated ${GEN_DIR})
  target_compile_options(${target} PRIVATE -w)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
