# V4L2 and libcamera sources (capvm). Device-free parts run as unit tests; the real
# drivers run in the VM (tests/vm/README.md).
if(TARGET st::capture_v4l2)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TURBOJPEG_TEST REQUIRED IMPORTED_TARGET libturbojpeg)
  st_add_test(jpeg_decoder_test SOURCES jpeg_decoder_test.cpp
    DEPS st::capture_v4l2 PkgConfig::TURBOJPEG_TEST LABELS unit)
  st_add_test(v4l2_unit_test SOURCES v4l2_unit_test.cpp DEPS st::capture_v4l2 LABELS unit)

  # vivid: one webcam-type capture input (fixed sizes and rates, like a UVC camera)
  st_add_vm_test(v4l2_vm_test SOURCES v4l2_vm_test.cpp DEPS st::capture_v4l2
    MODULES "vivid n_devs=1 node_types=0x1 num_inputs=1 input_types=0x0"
    TIMEOUT 120)
endif()
