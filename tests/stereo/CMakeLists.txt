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

# Calibration (OpenCV) against OpenCV's own stereo_calib sample, built here from the
# source opencv-doc ships (decompressed first where Debian ships it gzipped).
if(STEREOTRACK_WITH_OPENCV AND TARGET st::calib)
  set(stereo_calib_dir /usr/share/doc/opencv-doc/examples/cpp)
  set(stereo_calib_src "")
  if(EXISTS ${stereo_calib_dir}/stereo_calib.cpp)
    set(stereo_calib_src ${stereo_calib_dir}/stereo_calib.cpp)
  elseif(EXISTS ${stereo_calib_dir}/stereo_calib.cpp.gz)
    set(stereo_calib_src ${CMAKE_CURRENT_BINARY_DIR}/stereo_calib.cpp)
    execute_process(COMMAND gzip -dc ${stereo_calib_dir}/stereo_calib.cpp.gz
                    OUTPUT_FILE ${stereo_calib_src})
  endif()
  set(stereo_calib_reference "")
  if(stereo_calib_src AND TARGET opencv_highgui)
    add_executable(opencv_stereo_calib_reference ${stereo_calib_src})
    # OpenCV's sample code, compiled as shipped: not held to our warning flags.
    target_compile_options(opencv_stereo_calib_reference PRIVATE -w)
    target_link_libraries(opencv_stereo_calib_reference PRIVATE opencv_core opencv_imgproc
                          opencv_imgcodecs opencv_calib3d opencv_highgui)
    set(stereo_calib_reference $<TARGET_FILE:opencv_stereo_calib_reference>)
  else()
    message(STATUS "stereo_calib.cpp (opencv-doc) not found: the side-by-side test will skip")
  endif()
  find_package(ZLIB REQUIRED)
  st_add_test(calibration_test
    SOURCES calibration_sample_test.cpp calibration_synthetic_test.cpp
    DEPS st::calib st::replay ZLIB::ZLIB LABELS differential TIMEOUT 300)
  target_compile_definitions(calibration_test PRIVATE
    STEREOTRACK_OPENCV_SAMPLES="${STEREOTRACK_OPENCV_SAMPLES}"
    STEREO_CALIB_REFERENCE="${stereo_calib_reference}"
    ST_CALIBRATE_TOOL="$<TARGET_FILE:st-calibrate>")
  if(TARGET opencv_stereo_calib_reference)
    add_dependencies(calibration_test opencv_stereo_calib_reference st-calibrate)
  endif()
endif()

# 3-D accuracy on the renderer's sequences (src/render, from the track engineer); built
# once the renderer is in the tree.
if(TARGET st::render AND TARGET st::vision AND TARGET st::track)
  st_add_test(stereo_accuracy_test SOURCES stereo_accuracy_test.cpp
              DEPS st::stereo st::render st::vision st::track LABELS accuracy TIMEOUT 300)
endif()
