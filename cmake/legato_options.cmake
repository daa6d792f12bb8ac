# Compile options shared by every legato target: warnings as errors, a fixed instruction-set
# target (never -march=native) and no floating-point contraction, so that the estimator gives the
# same bits wherever it is inlined (RT binary, replay, tests).
set(LEGATO_ARCH_FLAGS "" CACHE STRING "Instruction-set flags, e.g. -march=x86-64-v3")

add_library(legato_options INTERFACE)
target_compile_options(legato_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
  -Wimplicit-fallthrough -Werror
  -ffp-contract=off
  ${LEGATO_ARCH_FLAGS})
# Eigen's own headers trip -Wnull-dereference with GCC 12 at -O3 inside fixed-size products.
target_compile_options(legato_options INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>)

if(LEGATO_SANITIZE)
  target_compile_options(legato_options INTERFACE -fsanitize=${LEGATO_SANITIZE}
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(legato_options INTERFACE -fsanitize=${LEGATO_SANITIZE})
endif()

# legato_unit_tests: every executable a test labelled unit runs, and nothing else. The asan and
# aarch64 presets build only this target (their test presets run only the unit label), which
# keeps the perception tools, the simulator's programs and the benchmarks out of those builds.
if(NOT TARGET legato_unit_tests)
  add_custom_target(legato_unit_tests)
endif()

# What every test translation unit is compiled with. The estimator's Eigen setting is defined
# for all of them (the tests that do not use the estimator are not changed by it) so that they
# all have the same flags and one precompiled header serves them all.
function(legato_test_compile_settings target)
  target_link_libraries(${target} PRIVATE GTest::gtest Eigen3::Eigen legato_options)
  target_compile_definitions(${target} PRIVATE
    LEGATO_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LEGATO_SHARED_DIR="${LEGATO_SHARED_DIR}"
    EIGEN_GEMM_TO_COEFFBASED_THRESHOLD=64)
endfunction()

# legato_test_pch: the precompiled header of the tests (googletest, Eigen, the standard headers
# most tests include), built once per build and reused by every test target (REUSE_FROM). It
# takes about 2 of the 6 s a test translation unit costs (-O3), in each of the three builds of
# make test. GCC refuses a header precompiled with other flags (-Winvalid-pch, an error here).
# LEGATO_TEST_PCH=OFF compiles the tests without it.
option(LEGATO_TEST_PCH "Compile the tests with one precompiled header" ON)
function(legato_use_test_pch target)
  if(NOT LEGATO_TEST_PCH)
    return()
  endif()
  if(NOT TARGET legato_test_pch)
    add_library(legato_test_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/test_pch.cpp)
    set_target_properties(legato_test_pch PROPERTIES UNITY_BUILD OFF)
    legato_test_compile_settings(legato_test_pch)
    target_precompile_headers(legato_test_pch PRIVATE
      <gtest/gtest.h> <Eigen/Dense> <Eigen/Geometry>
      <algorithm> <array> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <limits> <memory>
      <numbers> <optional> <random> <sstream> <string> <vector>)
  endif()
  target_precompile_headers(${target} REUSE_FROM legato_test_pch)
endfunction()

# legato_add_test(NAME name SOURCES ... LIBS ... LABELS ...)
function(legato_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  # Compiled file by file even where the preset sets CMAKE_UNITY_BUILD (asan, aarch64): the test
  # files of one executable each keep their own helpers in their anonymous namespaces.
  set_target_properties(${T_NAME} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main)
  legato_test_compile_settings(${T_NAME})
  legato_use_test_pch(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
  if("unit" IN_LIST T_LABELS)
    add_dependencies(legato_unit_tests ${T_NAME})
  endif()
endfunction()

# legato_split_long_cases(TEST CASES): the gtest cases CASES of TEST (a googletest filter,
# "Suite.CaseA:Suite.CaseB") run as a test of their own, TEST_long, with TEST's labels and slow;
# TEST runs all its other cases. The release preset runs both; the asan and aarch64 presets leave
# out the slow label, so these cases, whose long runs cost minutes under ASan + UBSan (-O1) and
# qemu-user, run only in the native release build, and the code they exercise is run there by
# TEST's other cases.
function(legato_split_long_cases test cases)
  get_test_property(${test} LABELS labels)
  get_test_property(${test} TIMEOUT timeout)
  set_tests_properties(${test} PROPERTIES ENVIRONMENT "GTEST_FILTER=-${cases}")
  add_test(NAME ${test}_long COMMAND ${test} --gtest_filter=${cases})
  set_tests_properties(${test}_long PROPERTIES LABELS "${labels};slow" TIMEOUT ${timeout})
endfunction()
