# Sparse stereo geometry and calibration files. No OpenCV here: this library runs on the
# board (cross builds may leave OpenCV out); OpenCV-based calibration lives in src/calib.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
st_add_library(stereo
  SOURCES file_storage.cpp file_storage_yaml.cpp file_storage_xml.cpp
          calibration_file.cpp calibration_checks.cpp
          undistort.cpp rectification.cpp triangulation.cpp
          epipolar_health.cpp stereo_triangulator.cpp
  DEPS st::core
  PRIVATE_DEPS Eigen3::Eigen)
