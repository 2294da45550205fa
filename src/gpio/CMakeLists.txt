# GPIO (capvm): the Gpio interface (gpio.h), the libgpiod v1 implementation, and the
# trigger output, status LED and enable/e-stop input built on it. Needs libgpiod-dev
# (for cross builds: libgpiod-dev:<arch>).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GPIOD QUIET IMPORTED_TARGET libgpiod)
endif()
if(GPIOD_FOUND)
  st_add_library(gpio SOURCES libgpiod_chip.cpp trigger_output.cpp
    DEPS st::core PRIVATE_DEPS PkgConfig::GPIOD)
  find_package(Threads REQUIRED)
  target_link_libraries(stereotrack_gpio PUBLIC Threads::Threads)
else()
  message(STATUS "gpio: not built (needs libgpiod-dev)")
endif()
