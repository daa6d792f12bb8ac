# offline/: recorded robot logs. The dataset reader (docs/dataset.md), the offline run of the
# estimator (legato-estimate) and the importers of ROS 1 bags and CSV logs (legato-import).
# Uses the estimator, the robot config and the evaluator; nothing of drivers, link, VO or AICP.
file(GLOB LEGATO_OFFLINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(legato_offline STATIC ${LEGATO_OFFLINE_SOURCES})
target_include_directories(legato_offline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_link_libraries(legato_offline PUBLIC legato_estimator legato_robot_config legato_eval
                      PRIVATE yaml-cpp legato_options)

add_executable(legato-estimate tools/legato_estimate_main.cpp tools/estimate_report.cpp)
target_link_libraries(legato-estimate PRIVATE legato_offline legato_options)
target_compile_definitions(legato-estimate PRIVATE
  LEGATO_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/hil_tests/eval/plot_run.py")

# legato-import: the importers (Python 3 with Debian's python3-rosbag and python3-yaml).
configure_file(importers/legato_import.py ${CMAKE_BINARY_DIR}/bin/legato-import COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)

if(LEGATO_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
