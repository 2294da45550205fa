# Capture: camera sources behind FrameSource (frame_source.h). Each backend is its own
# library in its own part file (v4l2.cmake, libcamera.cmake: capvm; aravis, replay and
# pairing: capnet), built where its package is, so that owners do not edit one file.
file(GLOB capture_parts ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT capture_parts)
foreach(part IN LISTS capture_parts)
  include(${part})
endforeach()
