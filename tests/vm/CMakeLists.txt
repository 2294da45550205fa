# The VM harness's own tests. Other folders use st_add_vm_test (cmake/StereotrackVm.cmake).

# x86-64 guest: a host test binary sees vivid's /dev/video0 and a working vcan0.
st_add_vm_test(vm_smoke_test SOURCES vm_smoke_test.cpp
  MODULES "vivid n_devs=1" vcan
  SETUP "ip link add dev vcan0 type vcan && ip link set vcan0 up"
  TIMEOUT 180)

# arm64 board guest: exit status, output and argument quoting; CPU and PL061 present.
if(STEREOTRACK_AARCH64_CXX AND NOT CMAKE_CROSSCOMPILING)
  st_add_aarch64_program(arm64_probe SOURCES arm64_probe.cpp)
  add_test(NAME vm_harness_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/harness_test.sh ${STEREOTRACK_VM_RUNNER}
                   ${arm64_probe_AARCH64})
  set_tests_properties(vm_harness_test PROPERTIES LABELS vm TIMEOUT 180 SKIP_RETURN_CODE 77)
endif()
