# config/loader: legato_config, the YAML -> RobotModel + EstimatorParams + DriversConfig loader
# (start-up only, never on the real-time path), and the legato-config-check tool.
# legato_robot_config: the robot and estimator sections alone (robot_config.hpp), with nothing of
# the drivers, the runtime or the link: what offline users and the installed package link.
set(LEGATO_ROBOT_CONFIG_SOURCES src/robot_config.cpp src/config_error.cpp src/yaml_reader.cpp
    src/robot_section.cpp src/estimator_section.cpp src/imu_presets.cpp)
add_library(legato_robot_config STATIC ${LEGATO_ROBOT_CONFIG_SOURCES})
target_include_directories(legato_robot_config
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legato_robot_config PUBLIC legato_estimator_headers
                      PRIVATE yaml-cpp legato_options)

file(GLOB LEGATO_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(TRANSFORM LEGATO_ROBOT_CONFIG_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM LEGATO_CONFIG_SOURCES ${LEGATO_ROBOT_CONFIG_SOURCES})
add_library(legato_config STATIC ${LEGATO_CONFIG_SOURCES})
# DriversConfig is plain data in a header of drivers/: legato_config uses that header only and
# links nothing of legato_drivers (which in turn knows nothing of YAML or of legato_config). The
# same holds for LinkConfig (perception_link/link), VoParams (perception_link/vo: no OpenCV) and
# AicpParams (perception_link/aicp: no PCL).
target_include_directories(legato_config
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/drivers/include
         ${PROJECT_SOURCE_DIR}/rt_core/runtime/include
         ${PROJECT_SOURCE_DIR}/perception_link/link/include
         ${PROJECT_SOURCE_DIR}/perception_link/wire/include
         ${PROJECT_SOURCE_DIR}/perception_link/vo/include
         ${PROJECT_SOURCE_DIR}/perception_link/aicp/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legato_config
  PUBLIC legato_robot_config legato_estimator_headers
  PRIVATE yaml-cpp legato_options)

add_executable(legato-config-check cli/config_check_main.cpp)
target_link_libraries(legato-config-check PRIVATE legato_config legato_options)

if(LEGATO_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
