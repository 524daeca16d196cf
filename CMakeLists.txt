cmake_minimum_required(VERSION 3.22)
project(actformer_dds VERSION 0.1.0 LANGUAGES CXX)

# Release by default: benchmarks and the demo should not run a debug build by accident.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ACTFORMER_BUILD_TESTS "Build the tests" ON)
option(ACTFORMER_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets (clang only; scripts/sanitize builds them with ASan and UBSan).
option(ACTFORMER_FUZZ "Build the libFuzzer targets" OFF)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Protobuf REQUIRED)
find_package(websocketpp REQUIRED)

find_program(FASTDDSGEN fastddsgen REQUIRED)

# Warnings apply to project code only (generated code is compiled without them).
set(ACTFORMER_WARNINGS -Wall -Wextra)

# libtorch, for the selection head's trainer (optional: without it the
# trainer and its tests are not built).
find_package(Torch QUIET)
# ONNX's protobuf classes, for writing the trained image backbone as ONNX
# from C++ (training/onnx_export.h; optional like libtorch).
find_package(ONNX QUIET)

# Layers, bottom up: common/ (incl. vehicle/), the nodes (agent/, ego/), and
# sim_harness/ on top, wiring the simulator into the nodes. Every library is
# declared with actformer_layer (cmake/layers.cmake).
include(cmake/layers.cmake)
add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(agent)
add_subdirectory(ego)
add_subdirectory(recording)
add_subdirectory(sim_harness)
add_subdirectory(training)
add_subdirectory(datasets)
add_subdirectory(interop)
actformer_write_layers()

if(ACTFORMER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ACTFORMER_FUZZ)
  add_subdirectory(fuzz)
endif()

if(ACTFORMER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
