# The V4L2 source's per-frame user-space cost, on a model of the driver below the
# V4l2Kernel seam (tests/capture/fake_v4l2_kernel.h). The same path against vivid in the
# VM: v4l2_vm_test (user CPU per frame from getrusage).
if(NOT TARGET st::capture_v4l2)
  return()
endif()
st_add_benchmark(v4l2_bench SOURCES v4l2_bench.cpp DEPS st::capture_v4l2)
target_include_directories(v4l2_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/capture ${PROJECT_SOURCE_DIR}/tests)
