st_add_test(body_unit_test
  SOURCES two_bone_ik_test.cpp body_solver_test.cpp skeleton_test.cpp bvh_test.cpp
          one_euro_filter_test.cpp
  DEPS st::body LABELS unit)
