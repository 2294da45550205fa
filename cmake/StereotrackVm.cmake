# Tests that run inside a guest booted by tests/vm/st-vm (Debian's kernel under qemu,
# TCG). See tests/vm/README.md.

set(STEREOTRACK_VM_RUNNER ${PROJECT_SOURCE_DIR}/tests/vm/st-vm CACHE INTERNAL "")

# st_add_vm_test(<name> [SOURCES ... [DEPS ...]] [COMMAND prog args...]
#                [ARCH x86_64|arm64] [MODULES "mod param=value..." ...]
#                [SETUP "busybox shell command" ...] [VM_ARGS ...] [LAUNCHER prog...]
#                [LABELS ...] [TIMEOUT s] [ARGS ...] [CROSS])
# With SOURCES: a GoogleTest executable <name> (like st_add_test) run inside the guest
# with ARGS. With COMMAND instead: that command line is run inside the guest. The whole
# executable runs in one boot: one guest per test binary, not per test case.
# LAUNCHER is put before the command inside the guest (e.g. tests/vm/with-udev).
# Labelled "vm" (plus LABELS); exit 77 (skip) when qemu or the kernel is absent.
# A SETUP string is one busybox sh command run before the chroot (use && to chain; a
# ';' would split the CMake list).
# CROSS: register the test in a cross build too (where it is normally left out), for a
# test of the target's own binaries in the guest of that architecture (ARCH arm64 in the
# aarch64 build): the executable is built for the target like the unit tests.
function(st_add_vm_test name)
  cmake_parse_arguments(ARG "CROSS" "TIMEOUT;ARCH"
                        "SOURCES;DEPS;LABELS;ARGS;MODULES;SETUP;VM_ARGS;COMMAND;LAUNCHER" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 180)  # seconds on a quiet machine; emulation on a loaded one is slow
  endif()
  # VM tests are registered by the host build only: cross builds run unit tests under
  # qemu-user, and their tests may link host-only targets (firmware core). An aarch64
  # test for the arm64 guest is built with st_add_aarch64_program (below) and run with
  # COMMAND ${<name>_AARCH64} ARCH arm64.
  # The executable is still declared (not built by default, linking the dependencies
  # that exist) so that callers may set properties on it.
  if(CMAKE_CROSSCOMPILING AND NOT ARG_CROSS)
    if(ARG_SOURCES)
      add_executable(${name} EXCLUDE_FROM_ALL ${ARG_SOURCES})
      target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
      foreach(dep IN LISTS ARG_DEPS)
        if(TARGET ${dep})
          target_link_libraries(${name} PRIVATE ${dep})
        endif()
      endforeach()
    endif()
    return()
  endif()
  if(NOT ARG_ARCH)
    set(ARG_ARCH x86_64)
  endif()
  math(EXPR guest_timeout "${ARG_TIMEOUT} - 10")
  set(vm ${STEREOTRACK_VM_RUNNER} --arch ${ARG_ARCH} --timeout ${guest_timeout})
  foreach(m IN LISTS ARG_MODULES)
    list(APPEND vm --module "${m}")
  endforeach()
  foreach(s IN LISTS ARG_SETUP)
    list(APPEND vm --setup "${s}")
  endforeach()
  list(APPEND vm ${ARG_VM_ARGS})
  if(ARG_SOURCES)
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main
      stereotrack_build_flags)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support
    set(cmd $<TARGET_FILE:${name}> ${ARG_ARGS})
  elseif(ARG_COMMAND)
    set(cmd ${ARG_COMMAND})
  else()
    message(FATAL_ERROR "st_add_vm_test(${name}): give SOURCES or COMMAND")
  endif()
  add_test(NAME ${name} COMMAND ${vm} -- ${ARG_LAUNCHER} ${cmd})
  set_tests_properties(${name} PROPERTIES LABELS "vm;${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    SKIP_RETURN_CODE 77)
endfunction()

# Where an aarch64 cross compiler is installed (g++-aarch64-linux-gnu) the host build can
# make small aarch64 programs for the arm64 board guest: st_add_aarch64_program(<name>
# SOURCES ... [LIBS ...]) builds build/.../<name>.aarch64 with the cross compiler
# against the host's multiarch arm64 libraries (libgtest-dev:arm64, libgpiod-dev:arm64).
# A stop-gap until a full cross build (toolchains/, app) carries such tests.
find_program(STEREOTRACK_AARCH64_CXX aarch64-linux-gnu-g++)
function(st_add_aarch64_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}.aarch64)
  set(srcs)
  foreach(s IN LISTS ARG_SOURCES)
    get_filename_component(abs ${s} ABSOLUTE)
    list(APPEND srcs ${abs})
  endforeach()
  set(incs -I${PROJECT_SOURCE_DIR}/src)
  foreach(i IN LISTS ARG_INCLUDES)
    list(APPEND incs -I${i})
  endforeach()
  add_custom_command(OUTPUT ${out}
    COMMAND ${STEREOTRACK_AARCH64_CXX} -std=c++20 -O2 -g -Wall -Wextra -Werror -pthread
            -MD -MF ${out}.d ${incs} -o ${out} ${srcs} ${ARG_LIBS}
    DEPENDS ${srcs} DEPFILE ${out}.d COMMAND_EXPAND_LISTS VERBATIM
    COMMENT "aarch64 program ${name}")
  add_custom_target(${name}_aarch64 ALL DEPENDS ${out})
  set(${name}_AARCH64 ${out} PARENT_SCOPE)
endfunction()
