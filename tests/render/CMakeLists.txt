# About 2 s of CPU (10 s under ASan); the timeout allows for a heavily shared machine.
st_add_test(render_unit_test SOURCES ray_table_test.cpp renderer_test.cpp scenario_test.cpp
            DEPS st::render LABELS unit TIMEOUT 300)
if(STEREOTRACK_WITH_OPENCV)
  st_add_test(render_differential_test SOURCES render_differential_test.cpp
              DEPS st::render ${OpenCV_LIBS} LABELS differential)
  # The command-line tool end to end: files written, readable by OpenCV, consistent.
  st_add_test(render_tool_test SOURCES render_tool_test.cpp
              DEPS st::render ${OpenCV_LIBS} LABELS integration
              ARGS $<TARGET_FILE:stereotrack-render> ${STEREOTRACK_TEST_DATA_DIR}/render_tool)
  add_dependencies(render_tool_test stereotrack-render)
endif()
