# V4L2 and libcamera sources (capvm). Device-free parts run as unit tests; the real
# drivers run in the VM (tests/vm/README.md).
if(TARGET st::capture_v4l2)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TURBOJPEG_TEST REQUIRED IMPORTED_TARGET libturbojpeg)
  st_add_test(jpeg_decoder_test SOURCES jpeg_decoder_test.cpp
    DEPS st::capture_v4l2 PkgConfig::TURBOJPEG_TEST LABELS unit)
  st_add_test(v4l2_unit_test SOURCES v4l2_unit_test.cpp DEPS st::capture_v4l2 LABELS unit)
  # the source's per-frame path on a model of the driver (allocation count, counters)
  st_add_test(v4l2_fake_kernel_test SOURCES v4l2_fake_kernel_test.cpp DEPS st::capture_v4l2
    LABELS unit)

  # vivid: one webcam-type capture input (fixed sizes and rates, like a UVC camera)
  st_add_vm_test(v4l2_vm_test SOURCES v4l2_vm_test.cpp DEPS st::capture_v4l2
    MODULES "vivid n_devs=1 node_types=0x1 num_inputs=1 input_types=0x0"
    TIMEOUT 240)
endif()

if(TARGET st::capture_libcamera)
  # vimc is not in Debian's kernel: built once from linux-source (cached, see
  # tests/vm/build-vimc.sh) before the test that loads it
  add_test(NAME vimc_module COMMAND ${PROJECT_SOURCE_DIR}/tests/vm/build-vimc.sh)
  set_tests_properties(vimc_module PROPERTIES LABELS vm TIMEOUT 600 SKIP_RETURN_CODE 77
    FIXTURES_SETUP vimc RESOURCE_LOCK vimc_build)
  # libcamera finds cameras through udev: tests/vm/with-udev starts it in the guest
  st_add_vm_test(libcamera_vm_test SOURCES libcamera_vm_test.cpp DEPS st::capture_libcamera
    MODULES vimc LAUNCHER ${PROJECT_SOURCE_DIR}/tests/vm/with-udev
    TIMEOUT 300)
  set_tests_properties(libcamera_vm_test PROPERTIES FIXTURES_REQUIRED vimc)
  # the source's side of the helper protocol, with a stand-in helper (no camera here)
  add_executable(libcamera_fake_helper libcamera_fake_helper.cpp)
  target_link_libraries(libcamera_fake_helper PRIVATE st::core stereotrack_build_flags)
  st_add_test(libcamera_unit_test SOURCES libcamera_unit_test.cpp DEPS st::capture_libcamera
    LABELS unit)
  add_dependencies(libcamera_unit_test libcamera_fake_helper)
  target_compile_definitions(libcamera_unit_test PRIVATE
    ST_LIBCAMERA_FAKE_HELPER="$<TARGET_FILE:libcamera_fake_helper>")
endif()
