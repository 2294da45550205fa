# Fuzz targets. scripts/ci.d/35-fuzz.sh (and docs in tests/fuzz/README.md) builds them with
# clang and libFuzzer; here, in the normal g++ builds, the same target is linked to a
# replay driver and run on the seed corpus plus seeded mutations as a unit test, so it
# keeps compiling and its properties keep holding.
add_executable(protocol_fuzz_replay protocol_fuzz.cpp fuzz_replay_main.cpp
  ${PROJECT_SOURCE_DIR}/firmware/core/gripper_controller.cpp
  ${PROJECT_SOURCE_DIR}/firmware/core/protocol_receiver.cpp)
target_include_directories(protocol_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(protocol_fuzz_replay PRIVATE st::protocol stereotrack_build_flags)
add_test(NAME protocol_fuzz_replay COMMAND protocol_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus 20000)
set_tests_properties(protocol_fuzz_replay PROPERTIES LABELS unit TIMEOUT 60)
