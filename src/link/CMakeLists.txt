# The wire protocol is header-only and freestanding: the firmware build includes the same
# files (firmware/CMakeLists.txt), so it is an INTERFACE target with no compiled sources.
add_library(stereotrack_protocol INTERFACE)
add_library(st::protocol ALIAS stereotrack_protocol)
target_include_directories(stereotrack_protocol INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)

# Host transports (Linux): serial tty and SocketCAN.
st_add_library(link SOURCES serial_port.cpp line_format.cpp socketcan_transport.cpp pose_frames.cpp
  DEPS st::protocol)
