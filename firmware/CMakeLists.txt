# Reference gripper-controller firmware (issue 3).
# - Host (added by the top-level CMakeLists): the hardware-free core as a library with its
#   unit and closed-loop tests.
# - MCU: a separate build of this folder alone with toolchains/arm-none-eabi.cmake,
#   producing stereotrack_gripper.elf/.bin for an STM32F405 (Cortex-M4, soft float);
#   scripts/ci.d/30-firmware.sh builds it and reports its flash/RAM use.
cmake_minimum_required(VERSION 3.25)
if(NOT PROJECT_NAME)
  project(stereotrack_firmware LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

get_filename_component(ST_REPO_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../src ABSOLUTE)
set(ST_FIRMWARE_CORE core/gripper_controller.cpp core/protocol_receiver.cpp)

if(CMAKE_CROSSCOMPILING)
  set(ST_FW_WARNINGS -Wall -Wextra -Werror -Wdouble-promotion -Wfloat-conversion)
  add_executable(stereotrack_gripper.elf ${ST_FIRMWARE_CORE}
    mcu/stm32f4_startup.cpp mcu/stm32f4_board.cpp mcu/main.cpp)
  target_include_directories(stereotrack_gripper.elf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ST_REPO_SRC})
  target_compile_options(stereotrack_gripper.elf PRIVATE ${ST_FW_WARNINGS} -Os -g)
  target_link_options(stereotrack_gripper.elf PRIVATE -nostartfiles
    -T${CMAKE_CURRENT_SOURCE_DIR}/mcu/stm32f405.ld
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/stereotrack_gripper.map -Wl,--print-memory-usage)
  set_target_properties(stereotrack_gripper.elf PROPERTIES LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/mcu/stm32f405.ld)
  add_custom_command(TARGET stereotrack_gripper.elf POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary stereotrack_gripper.elf stereotrack_gripper.bin
    COMMAND ${CMAKE_SIZE} -A -d stereotrack_gripper.elf
    COMMAND ${CMAKE_SIZE} -B -d stereotrack_gripper.elf
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  return()
endif()

add_library(stereotrack_firmware_core STATIC ${ST_FIRMWARE_CORE})
add_library(st::firmware_core ALIAS stereotrack_firmware_core)
target_include_directories(stereotrack_firmware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stereotrack_firmware_core PUBLIC st::protocol PRIVATE stereotrack_build_flags)
# The firmware must not need floating point: the host build enforces it as well.
target_compile_options(stereotrack_firmware_core PRIVATE -Wdouble-promotion -Wfloat-conversion)

if(STEREOTRACK_BUILD_TESTS)
  find_package(GTest REQUIRED)
  st_add_test(firmware_unit_test
    SOURCES tests/controller_test.cpp tests/receiver_test.cpp tests/closed_loop_test.cpp
    DEPS st::firmware_core LABELS unit)
endif()
