# Interop with another DDS vendor: Eclipse Cyclone DDS (Debian's
# cyclonedds-dev) speaking the project's wire contract from the same idl/
# through its own code generator (idlc). Built when Cyclone DDS is present.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: the interop peer and test are skipped")
  return()
endif()
enable_language(C)
set(ACTFORMER_CYCLONE_FOUND ON PARENT_SCOPE)

set(IDL_DIR ${PROJECT_SOURCE_DIR}/idl)
idlc_generate(TARGET actformer_cyclone_types
  FILES ${IDL_DIR}/common_types.idl ${IDL_DIR}/agent_pose.idl ${IDL_DIR}/query.idl ${IDL_DIR}/detections.idl
        ${IDL_DIR}/world_state.idl ${IDL_DIR}/link_stats.idl ${IDL_DIR}/node_ready.idl
  INCLUDES ${IDL_DIR}
  WARNINGS no-implicit-extensibility)

add_executable(actformer_cyclone_peer cyclone_peer.c)
target_link_libraries(actformer_cyclone_peer PRIVATE actformer_cyclone_types CycloneDDS::ddsc)
