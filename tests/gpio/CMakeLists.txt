# GPIO (capvm). The logic runs as unit tests over a fake line; the libgpiod path on the
# emulated arm64 board's real PL061 (tests/vm/README.md).
if(TARGET st::gpio)
  st_add_test(gpio_unit_test SOURCES gpio_unit_test.cpp DEPS st::gpio LABELS unit)
endif()

# The arm64 board guest runs an aarch64 build of the test against the multiarch
# libgpiod and gtest (libgpiod-dev:arm64, libgtest-dev:arm64, see scripts/deps/vm.txt).
if(STEREOTRACK_AARCH64_CXX AND NOT CMAKE_CROSSCOMPILING AND TARGET st::gpio
   AND EXISTS /usr/lib/aarch64-linux-gnu/libgpiod.so AND EXISTS /usr/lib/aarch64-linux-gnu/libgtest.a)
  st_add_aarch64_program(gpio_vm_test
    SOURCES gpio_vm_test.cpp ${PROJECT_SOURCE_DIR}/src/gpio/libgpiod_chip.cpp
            ${PROJECT_SOURCE_DIR}/src/gpio/trigger_output.cpp
    LIBS -lgpiod -lgtest -lgtest_main)
  # gpio_keys binds the board's power-button key to line 3: a line the kernel holds
  st_add_vm_test(gpio_vm_test COMMAND ${gpio_vm_test_AARCH64} ARCH arm64 MODULES gpio_keys
    TIMEOUT 180)
endif()
