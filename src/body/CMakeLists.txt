# Mocap profile (paper 1): end effectors -> skeleton by inverse kinematics -> BVH/JSON.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
st_add_library(body
  SOURCES skeleton.cpp two_bone_ik.cpp body_solver.cpp bvh_writer.cpp
  DEPS st::core Eigen3::Eigen
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
