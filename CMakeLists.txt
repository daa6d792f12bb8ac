cmake_minimum_required(VERSION 3.25)
project(legato VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable of a preset lands in build/<preset>/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(LEGATO_BUILD_TESTS "Build the tests" ON)
option(LEGATO_BUILD_BENCH "Build legato-bench (Google Benchmark)" ON)
option(LEGATO_BUILD_PERCEPTION
       "Build the perception computer's programs (VO with OpenCV; legato-perception)" ON)
set(LEGATO_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
set(LEGATO_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding paper.txt and data/ (real third-party data for tests labelled realdata)")

include(cmake/legato_options.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(cmake/find_yaml_cpp.cmake)
if(LEGATO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(common)
add_subdirectory(rt_core/estimator)
add_subdirectory(drivers)
add_subdirectory(perception_link)
add_subdirectory(config/loader)
# URDF import (liburdfdom) and its check against KDL: host tools, not cross-built.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(config/urdf)
endif()
add_subdirectory(hil_tests/eval)
add_subdirectory(offline)
add_subdirectory(hil_tests/sim)
add_subdirectory(rt_core/runtime)
add_subdirectory(hil_tests/can)
add_subdirectory(hil_tests/net)
if(LEGATO_BUILD_TESTS)
  add_subdirectory(hil_tests/rig)
  # scripts/lint_units.py (the translation units of make lint) on a compile database of its own.
  add_test(NAME lint_units_test COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/tests/test_lint_units.sh)
  set_tests_properties(lint_units_test PROPERTIES LABELS tools
                       ENVIRONMENT "PYTHON=/usr/bin/python3")
endif()
# cmake --install: the estimator, the robot config, the evaluator and the offline reader as a
# package (find_package(legato): legato::estimator, ...; docs/offline.md).
include(cmake/legato_install.cmake)
if(LEGATO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
