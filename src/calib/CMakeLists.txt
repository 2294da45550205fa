# Stereo calibration (Zhang's method through OpenCV) and its thin tool st-calibrate.
# Host-side only: builds without OpenCV leave it out; the board loads the files it
# writes with st::stereo, which needs no OpenCV.
if(NOT STEREOTRACK_WITH_OPENCV)
  return()
endif()
find_package(ZLIB REQUIRED)
st_add_library(calib
  SOURCES calibration_pattern.cpp image_pairs.cpp stereo_calibrator.cpp live_capture.cpp
          progress_bar.cpp calibrate_command.cpp
  DEPS st::stereo st::capture ${OpenCV_LIBS}
  PRIVATE_DEPS ZLIB::ZLIB)
add_executable(st-calibrate st_calibrate_main.cpp)
target_link_libraries(st-calibrate PRIVATE st::calib stereotrack_build_flags)
