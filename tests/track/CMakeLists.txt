add_library(track_scenario_harness STATIC scenario_harness.cpp)
target_include_directories(track_scenario_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(track_scenario_harness PUBLIC st::track st::render PRIVATE stereotrack_build_flags)
add_executable(track_scenario_report run_scenario_main.cpp)
target_link_libraries(track_scenario_report PRIVATE track_scenario_harness stereotrack_build_flags)


# The rules of paper 1 §4 and the tracker on hand-drawn frames (no OpenCV, no renderer).
st_add_test(track_unit_test SOURCES rules_test.cpp tracker_test.cpp hidden_test.cpp
            DEPS st::track LABELS unit)

# The renderer's scenarios, both cameras, tracker against the naive baseline (about 70 s of CPU:
# rendering dominates).
st_add_test(track_accuracy_test SOURCES scenario_accuracy_test.cpp
            DEPS track_scenario_harness LABELS accuracy TIMEOUT 600)
