if(STEREOTRACK_WITH_OPENCV)
  st_add_test(servo_differential_test
    SOURCES corners_differential_test.cpp homography_pose_differential_test.cpp
            shape_differential_test.cpp
    DEPS st::servo ${OpenCV_LIBS} LABELS differential TIMEOUT 300)
  target_compile_definitions(servo_differential_test PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}")
endif()
st_add_test(servo_unit_test
  SOURCES shape_test.cpp pick_place_test.cpp gripper_marker_test.cpp
  DEPS st::servo LABELS unit)
