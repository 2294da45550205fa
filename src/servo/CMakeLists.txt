# Servo profile (paper 2): corners on the gripper blob, image<->table homography,
# gripper pose, PCA shape classes, pick-and-place setpoints and servo error.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
st_add_library(servo
  SOURCES corners.cpp homography.cpp plane_pose.cpp shape.cpp pick_place.cpp gripper_marker.cpp
  DEPS st::core st::vision st::protocol Eigen3::Eigen)
