st_add_test(core_unit_test SOURCES image_test.cpp pixel_format_test.cpp
            DEPS st::core LABELS unit)
if(STEREOTRACK_WITH_OPENCV)
  st_add_test(core_differential_test SOURCES camera_model_differential_test.cpp
              DEPS st::core ${OpenCV_LIBS} LABELS differential)
endif()
