cmake_minimum_required(VERSION 3.25)
project(stereotrack VERSION 0.1.0 DESCRIPTION "Stereo colour-target tracking appliance"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(STEREOTRACK_WERROR "Treat warnings as errors" ON)
option(STEREOTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STEREOTRACK_BUILD_TESTS "Build tests and benchmarks" ON)
# OpenCV is the oracle in tests and the tool library for calibration and replay, never
# on the per-frame hot path; cross builds may leave it out (its arm64 -dev packages pull
# ~500 packages), which drops the tools and differential tests that need it.
option(STEREOTRACK_WITH_OPENCV "Build the parts that use OpenCV" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(StereotrackTargets)
include(StereotrackVm)
include(GNUInstallDirs)

if(STEREOTRACK_WITH_OPENCV)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
endif()

add_subdirectory(src)

if(STEREOTRACK_BUILD_TESTS)
  enable_testing()
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/CMakeLists.txt AND NOT CMAKE_CROSSCOMPILING)
  # The firmware's hardware-free core is built and tested on the host; the MCU image
  # itself is a separate build with toolchains/arm-none-eabi.cmake.
  # Before tests/: the link tests drive the firmware core (st::firmware_core).
  add_subdirectory(firmware)
endif()

if(STEREOTRACK_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/StereotrackPackaging.cmake)
  include(StereotrackPackaging)
endif()
