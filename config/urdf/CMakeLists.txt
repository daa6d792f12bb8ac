# config/urdf: robot descriptions in. legato_urdf_import (liburdfdom) builds legato's robot:
# section from a URDF; legato-urdf is its command, legato-xacro (Python) expands a xacro file to
# URDF without ROS. Start-up and tooling only: nothing here is on the real-time path, and the
# `legato` binary does not link it. The tests check the imported kinematics against KDL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(legato_urdf_import STATIC src/urdf_import.cpp src/urdf_parse.cpp
            src/robot_section_yaml.cpp)
target_include_directories(legato_urdf_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legato_urdf_import PUBLIC legato_estimator_headers
                      PRIVATE PkgConfig::URDFDOM legato_options)

add_executable(legato-urdf cli/legato_urdf_main.cpp)
target_link_libraries(legato-urdf PRIVATE legato_urdf_import legato_options)

configure_file(legato_xacro.py ${CMAKE_BINARY_DIR}/bin/legato-xacro COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)

if(LEGATO_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
