# A program of a robot team's own, outside legato's tree, linked against the installed package:
#   cmake --install build/release --prefix /opt/legato
#   cmake -S offline/examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/opt/legato
#   cmake --build /tmp/consumer && /tmp/consumer/my_estimator ROBOT.yaml DATASET OUT.tum
# legato::estimator brings the instruction-set flags the library was built with.
cmake_minimum_required(VERSION 3.25)
project(legato_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(legato CONFIG REQUIRED)
add_executable(my_estimator my_estimator.cpp)
target_link_libraries(my_estimator PRIVATE legato::offline legato::robot_config legato::estimator)
