# Capture: camera sources behind FrameSource (frame_source.h) and the stereo pairing
# stage. st::capture is hardware-free and builds everywhere (also in cross builds
# without OpenCV); each camera backend is its own library, built where its package is.

# Pairing and its statistics (capnet).
st_add_library(capture SOURCES skew_stats.cpp stereo_pairer.cpp DEPS st::core)

# Camera backends, each in its own part file so that their owners do not edit one
# file: v4l2.cmake, libcamera.cmake (capvm); Aravis, replay (capnet) may do the same.
file(GLOB capture_parts ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT capture_parts)
foreach(part IN LISTS capture_parts)
  include(${part})
endforeach()
