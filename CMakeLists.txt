cmake_minimum_required(VERSION 3.18)
project(depth_hints VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DEPTH_HINTS_BUILD_TESTS "Build the test suite" ON)
# The trainer (lib/train, `train`/`predict` commands) is built by default when LibTorch is found.
find_package(Torch QUIET)
set(depth_hints_trainer_default OFF)
if(Torch_FOUND)
  set(depth_hints_trainer_default ON)
endif()
option(DEPTH_HINTS_BUILD_TRAINER "Build the LibTorch trainer (needs libtorch-dev)"
  ${depth_hints_trainer_default})
if(DEPTH_HINTS_BUILD_TRAINER AND NOT Torch_FOUND)
  message(FATAL_ERROR "DEPTH_HINTS_BUILD_TRAINER needs LibTorch: install libtorch-dev (./setup.sh)")
endif()
option(DEPTH_HINTS_WERROR "Treat compiler warnings as errors (CI and ./setup.sh test)" OFF)

include(cmake/CompilerOptions.cmake)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(lib)
add_subdirectory(apps)
include(cmake/Packaging.cmake)

if(DEPTH_HINTS_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    message(FATAL_ERROR "The tests need GoogleTest (libgtest-dev): run ./setup.sh test, or "
      "configure with -DDEPTH_HINTS_BUILD_TESTS=OFF to build only the tool")
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()
depth_hints_check_warnings(${PROJECT_SOURCE_DIR})
