# Common compile settings and helpers shared by every stage.

add_library(stereotrack_build_flags INTERFACE)
target_compile_options(stereotrack_build_flags INTERFACE
  -Wall -Wextra -Wnon-virtual-dtor -Wimplicit-fallthrough
  $<$<BOOL:${STEREOTRACK_WERROR}>:-Werror>)

if(STEREOTRACK_SANITIZE)
  target_compile_options(stereotrack_build_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(stereotrack_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# st_add_library(<name> SOURCES ... [DEPS ...])
# A stage library: target stereotrack_<name>, alias st::<name>, public include root src/.
function(st_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(stereotrack_${name} STATIC ${ARG_SOURCES})
  add_library(st::${name} ALIAS stereotrack_${name})
  target_include_directories(stereotrack_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
  target_link_libraries(stereotrack_${name} PUBLIC ${ARG_DEPS} PRIVATE stereotrack_build_flags
    ${ARG_PRIVATE_DEPS})
endfunction()

# Parsing <gtest/gtest.h> costs about 2.5 s of CPU per test file: measured, it was
# close to half of the whole tests' compile time, paid again in every CI build (release,
# asan, two cross builds). One precompiled header, built once per build tree and reused
# by every test (the tests share stereotrack_build_flags, so one PCH fits them all).
option(STEREOTRACK_TEST_PCH "Precompile GoogleTest's header once for all tests" ON)
function(_st_test_pch)
  if(TARGET stereotrack_test_pch)
    return()
  endif()
  # An executable like the tests, so that it is compiled with the same -fPIE setting.
  file(WRITE ${CMAKE_BINARY_DIR}/stereotrack_test_pch.cpp "int main() { return 0; }\n")
  add_executable(stereotrack_test_pch ${CMAKE_BINARY_DIR}/stereotrack_test_pch.cpp)
  target_link_libraries(stereotrack_test_pch PRIVATE GTest::gtest stereotrack_build_flags)
  target_precompile_headers(stereotrack_test_pch PRIVATE
    <gtest/gtest.h> <algorithm> <array> <cmath> <cstdint> <cstring> <fstream> <functional>
    <map> <memory> <optional> <sstream> <string> <vector>)
endfunction()

# st_add_test(<name> SOURCES ... [DEPS ...] LABELS ... [TIMEOUT s] [ARGS ...])
# A GoogleTest executable registered with ctest. Labels: unit, differential, vm, gige,
# accuracy, integration, slow. Exit code 77 means "skipped" (device or data absent).
function(st_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main
    stereotrack_build_flags)
  # Shared test support (tests/support/*.h).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(STEREOTRACK_TEST_PCH)
    _st_test_pch()
    target_precompile_headers(${name} REUSE_FROM stereotrack_test_pch)
    # Through the PCH, GCC 12 reports its known -O2 false positives for std::string and
    # std::vector code inlined from the standard headers (array-bounds, stringop-*,
    # restrict) in the tests; the product's code has no PCH and keeps the warnings.
    target_compile_options(${name} PRIVATE -Wno-array-bounds -Wno-stringop-overflow
      -Wno-stringop-overread -Wno-restrict)
  endif()
  add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    # qemu-user runs these 5-20x slower than native
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 4")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    SKIP_RETURN_CODE 77)
endfunction()
