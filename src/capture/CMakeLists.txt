# Capture: camera sources behind FrameSource (frame_source.h) and the stereo pairing
# stage. st::capture is hardware-free and builds everywhere (also in cross builds
# without OpenCV); each camera backend is its own library, built where its package is.
find_package(Threads REQUIRED)

# Pairing, its statistics, and the stereo sources built on it (capnet).
st_add_library(capture
  SOURCES skew_stats.cpp stereo_pairer.cpp paired_stereo_source.cpp side_by_side_source.cpp
  DEPS st::core Threads::Threads)

# Camera backends, each in its own part file so that their owners do not edit one
# file: v4l2.cmake, libcamera.cmake (capvm); aravis.cmake, replay.cmake (capnet).
file(GLOB capture_parts ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT capture_parts)
foreach(part IN LISTS capture_parts)
  include(${part})
endforeach()
