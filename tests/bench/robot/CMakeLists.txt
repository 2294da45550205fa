# Per-frame paths of the application profiles (docs/PERFORMANCE.md, "Application profiles").
st_add_benchmark(body_bench SOURCES body_bench.cpp DEPS st::body)
if(STEREOTRACK_WITH_OPENCV)
  st_add_benchmark(servo_bench SOURCES servo_bench.cpp DEPS st::servo ${OpenCV_LIBS})
  target_compile_definitions(servo_bench PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
endif()
