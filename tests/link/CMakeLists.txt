# The tests' DBC reader, compiled once for every test that reads docs/stereotrack.dbc.
add_library(link_test_dbc STATIC dbc_reader.cpp)
target_link_libraries(link_test_dbc PRIVATE stereotrack_build_flags)

st_add_test(link_protocol_test
  SOURCES protocol_test.cpp protocol_property_test.cpp serial_framing_test.cpp
          protocol_spec_test.cpp dbc_test.cpp protocol_doc_test.cpp
  DEPS st::protocol link_test_dbc LABELS unit)
target_compile_definitions(link_protocol_test PRIVATE
  STEREOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(protocol_docgen protocol_docgen.cpp)
target_link_libraries(protocol_docgen PRIVATE st::protocol stereotrack_build_flags)

st_add_test(link_unit_test SOURCES pose_frames_test.cpp line_format_test.cpp
  DEPS st::link LABELS unit)

st_add_test(link_serial_pty_test SOURCES serial_pty_test.cpp
  DEPS st::link link_test_dbc LABELS integration TIMEOUT 60)
target_compile_definitions(link_serial_pty_test PRIVATE
  STEREOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# SocketCAN on a real kernel: vcan0 (classic, MTU 16; vcan defaults to FD), vcan1 (CAN FD, MTU 72), vcan2 (gets a
# token-bucket qdisc in the test to provoke ENOBUFS), vcan3 (taken down and up).
# st::firmware_core (the hardware-free firmware core) is built on the host only.
if(COMMAND st_add_vm_test AND TARGET st::firmware_core)
  st_add_vm_test(link_can_vm_test SOURCES can_vm_test.cpp
    DEPS st::link st::core st::firmware_core link_test_dbc
    MODULES vcan sch_tbf
    SETUP "ip link add dev vcan0 type vcan && ip link set vcan0 mtu 16 && ip link set vcan0 up && ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set vcan1 up && ip link add dev vcan2 type vcan && ip link set vcan2 up && ip link add dev vcan3 type vcan && ip link set vcan3 up"
    TIMEOUT 240)
  target_compile_definitions(link_can_vm_test PRIVATE STEREOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
