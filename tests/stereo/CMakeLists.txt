st_add_test(stereo_unit_test
  SOURCES file_storage_test.cpp calibration_file_test.cpp geometry_test.cpp
          triangulation_test.cpp stereo_triangulator_test.cpp
  DEPS st::stereo LABELS unit)

if(STEREOTRACK_WITH_OPENCV)
  st_add_test(stereo_differential_test
    SOURCES file_storage_differential_test.cpp geometry_differential_test.cpp
    DEPS st::stereo ${OpenCV_LIBS} LABELS differential)
  target_compile_definitions(stereo_differential_test PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
endif()
