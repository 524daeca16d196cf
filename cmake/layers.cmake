# The layers of the project as build targets. Each library is one layer:
# the files it owns (folders, or globs for generated headers), the layers it
# may use (its link dependencies, nothing else) and the outside libraries it
# may use. docs/ARCHITECTURE.md's "may use" table is this list, and the
# ctest check Layers.IncludesFollowTheTable (scripts/check-layers) reads
# every #include against it and the table against it. A layer may use what
# the layers it uses may use, transitively.
#
#   actformer_layer(NAME OWNS path... [SOURCES src...] [USES layer...]
#                   [EXTERNAL name...] [PRIVATE_EXTERNAL name...])
#   actformer_program(NAME OWNS file... SOURCES src... [USES layer...]
#                     [EXTERNAL name...] [OUTPUT_NAME binary])
#
# EXTERNAL names are the ones below; they are linked PUBLIC (PRIVATE for
# PRIVATE_EXTERNAL, which the layer's users do not inherit).

set(ACTFORMER_EXTERNAL_fastcdr fastcdr)
set(ACTFORMER_EXTERNAL_fastrtps fastrtps)
set(ACTFORMER_EXTERNAL_Eigen Eigen3::Eigen)
set(ACTFORMER_EXTERNAL_OpenCV ${OpenCV_LIBS})
set(ACTFORMER_EXTERNAL_protobuf protobuf::libprotobuf)
set(ACTFORMER_EXTERNAL_spdlog spdlog::spdlog)
set(ACTFORMER_EXTERNAL_nlohmann_json nlohmann_json::nlohmann_json)
set(ACTFORMER_EXTERNAL_CLI11 CLI11::CLI11)
set(ACTFORMER_EXTERNAL_threads Threads::Threads)
set(ACTFORMER_EXTERNAL_zlib ZLIB::ZLIB)
set(ACTFORMER_EXTERNAL_openssl OpenSSL::Crypto)
set(ACTFORMER_EXTERNAL_torch "${TORCH_LIBRARIES}")
# websocketpp over standalone Asio (libwebsocketpp-dev, libasio-dev), header-only:
# the live view's server (recording/foxglove_ws). Files including it build as C++17.
add_library(actformer_websocketpp INTERFACE)
target_link_libraries(actformer_websocketpp INTERFACE websocketpp::websocketpp Threads::Threads)
target_compile_definitions(actformer_websocketpp INTERFACE ASIO_STANDALONE)
set(ACTFORMER_EXTERNAL_websocketpp actformer_websocketpp)
# ONNX's protobuf classes (libonnx-dev; the target brings ONNX_ML and ONNX_NAMESPACE=onnx).
set(ACTFORMER_EXTERNAL_onnx onnx_proto)

function(_actformer_externals out)
  set(libs "")
  foreach(name ${ARGN})
    if(NOT DEFINED ACTFORMER_EXTERNAL_${name})
      message(FATAL_ERROR "unknown external library '${name}' (cmake/layers.cmake)")
    endif()
    list(APPEND libs ${ACTFORMER_EXTERNAL_${name}})
  endforeach()
  set(${out} ${libs} PARENT_SCOPE)
endfunction()

function(_actformer_record_layer name kind)
  cmake_parse_arguments(R "" "" "OWNS;USES;EXTERNAL;PRIVATE_EXTERNAL" ${ARGN})
  string(REPLACE ";" "," owns "${R_OWNS}")
  string(REPLACE ";" "," uses "${R_USES}")
  string(REPLACE ";" "," external "${R_EXTERNAL}")
  string(REPLACE ";" "," private_external "${R_PRIVATE_EXTERNAL}")
  set_property(GLOBAL APPEND PROPERTY ACTFORMER_LAYER_LINES
    "${kind}\t${name}\t${owns}\t${uses}\t${external}\t${private_external}")
endfunction()

function(actformer_layer name)
  cmake_parse_arguments(L "" "" "OWNS;SOURCES;USES;EXTERNAL;PRIVATE_EXTERNAL" ${ARGN})
  _actformer_externals(public_libs ${L_EXTERNAL})
  _actformer_externals(private_libs ${L_PRIVATE_EXTERNAL})
  if(L_SOURCES)
    add_library(${name} STATIC ${L_SOURCES})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_compile_options(${name} PRIVATE ${ACTFORMER_WARNINGS})
    target_link_libraries(${name} PUBLIC ${L_USES} ${public_libs} PRIVATE ${private_libs})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${L_USES} ${public_libs})
  endif()
  _actformer_record_layer(${name} layer OWNS ${L_OWNS} USES ${L_USES} EXTERNAL ${L_EXTERNAL}
                          PRIVATE_EXTERNAL ${L_PRIVATE_EXTERNAL})
endfunction()

function(actformer_program name)
  cmake_parse_arguments(P "" "OUTPUT_NAME" "OWNS;SOURCES;USES;EXTERNAL" ${ARGN})
  _actformer_externals(libs ${P_EXTERNAL})
  add_executable(${name} ${P_SOURCES})
  if(P_OUTPUT_NAME)
    set_target_properties(${name} PROPERTIES OUTPUT_NAME ${P_OUTPUT_NAME})
  endif()
  target_compile_options(${name} PRIVATE ${ACTFORMER_WARNINGS})
  target_link_libraries(${name} PRIVATE ${P_USES} ${libs})
  _actformer_record_layer(${name} program OWNS ${P_OWNS} USES ${P_USES} EXTERNAL ${P_EXTERNAL})
endfunction()

# Writes every layer and program into <build>/layers.tsv for the check.
function(actformer_write_layers)
  get_property(lines GLOBAL PROPERTY ACTFORMER_LAYER_LINES)
  string(REPLACE ";" "\n" text "${lines}")
  file(WRITE ${PROJECT_BINARY_DIR}/layers.tsv "kind\tname\towns\tuses\texternal\tprivate_external\n${text}\n")
endfunction()
