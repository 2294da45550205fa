if(NOT TARGET st::app)
  return()
endif()
st_add_test(app_unit_test
  SOURCES drop_oldest_queue_test.cpp latency_histogram_test.cpp config_test.cpp text_sinks_test.cpp
          link_sinks_test.cpp pipeline_heartbeat_test.cpp
  DEPS st::app LABELS unit)

# The daemon as a process: sd_notify protocol, reloads, signals, malformed configs.
st_add_test(app_daemon_test SOURCES daemon_notify_test.cpp bad_config_test.cpp
  DEPS st::core LABELS integration TIMEOUT 60)
target_compile_definitions(app_daemon_test PRIVATE
  STEREOTRACKD_PATH="$<TARGET_FILE:stereotrackd>"
  STEREOTRACK_APP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(app_daemon_test stereotrackd)

st_add_test(app_cli_test SOURCES cli_test.cpp DEPS st::core LABELS integration TIMEOUT 120)
target_compile_definitions(app_cli_test PRIVATE
  STEREOTRACK_CLI_PATH="$<TARGET_FILE:stereotrack>"
  STEREOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
add_dependencies(app_cli_test stereotrack)

if(TARGET st::vision)
  st_add_test(app_vision_processor_test SOURCES vision_processor_test.cpp taught_colour_test.cpp
    DEPS st::app st::vision LABELS unit)
  if(TARGET st::stereo)
    target_compile_definitions(app_vision_processor_test PRIVATE STEREOTRACK_HAVE_STEREO)
  endif()
endif()

# Resident set of the daemon under a looping full-speed replay with every output on.
st_add_test(app_memory_test SOURCES memory_soak_test.cpp DEPS st::app LABELS integration TIMEOUT 120)
target_compile_definitions(app_memory_test PRIVATE
  STEREOTRACKD_PATH="$<TARGET_FILE:stereotrackd>"
  STEREOTRACK_CLI_PATH="$<TARGET_FILE:stereotrack>"
  STEREOTRACK_APP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(app_memory_test PRIVATE st::protocol)
add_dependencies(app_memory_test stereotrackd stereotrack)
# The same in a VM with vcan0: CAN output on too, its frames decoded from the bus and
# checked against the test pattern's ground truth.
if(COMMAND st_add_vm_test AND NOT CMAKE_CROSSCOMPILING)
  st_add_vm_test(app_memory_vm_test COMMAND $<TARGET_FILE:app_memory_test>
    MODULES vcan can_raw
    SETUP "ip link add dev vcan0 type vcan && ip link set vcan0 up"
    TIMEOUT 180)
endif()

# Board in the loop: the aarch64 stereotrackd of the cross build on the emulated
# Cortex-A72 board (Debian's arm64 kernel) with two vivid cameras, each looping the
# rendered frames this test queues on its HDMI output into its HDMI capture, and vcan0;
# the poses on the bus are checked against the renderer's ground truth. Run by the
# cross-aarch64 CI stage (scripts/ci.d/40-cross-aarch64.sh, label vm).
if(COMMAND st_add_vm_test AND CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64"
   AND TARGET st::capture_v4l2 AND TARGET st::link AND TARGET st::render AND TARGET st::replay)
  # vivid: two instances, each one HDMI input and one HDMI output (node_types 0x101:
  # video capture + video output; input_types 3: HDMI; output_types bit 0: HDMI)
  st_add_vm_test(board_loop_vm_test SOURCES board_loop_test.cpp DEPS st::app st::protocol
    ARCH arm64 CROSS
    MODULES "vivid n_devs=2 node_types=0x101,0x101 num_inputs=1,1 input_types=0x3,0x3 num_outputs=1,1 output_types=0x1,0x1"
            vcan can_raw
    SETUP "ip link add dev vcan0 type vcan && ip link set vcan0 up"
    # two vCPUs: rendering the sequence in the guest (two threads) takes half as long
    VM_ARGS --smp 2
    TIMEOUT 90)
  target_compile_definitions(board_loop_vm_test PRIVATE STEREOTRACKD_PATH="$<TARGET_FILE:stereotrackd>")
  add_dependencies(board_loop_vm_test stereotrackd)
endif()
