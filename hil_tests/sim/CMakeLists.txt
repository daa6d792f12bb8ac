# hil_tests/sim: the simulated robot, world and sensors (the embedded default dataset).
add_library(legato_sim STATIC
  src/base_motion.cpp src/trot_gait.cpp src/leg_ik.cpp src/imu_profile.cpp src/robot_simulator.cpp
  src/standing_pose.cpp src/leg_errors.cpp)
target_include_directories(legato_sim PUBLIC include)
target_link_libraries(legato_sim PUBLIC legato_estimator PRIVATE legato_options)

add_executable(legato-sim tools/legato_sim_main.cpp)
target_link_libraries(legato-sim PRIVATE legato_sim legato_eval legato_config legato_options)
target_compile_definitions(legato-sim PRIVATE LEGATO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(LEGATO_BUILD_TESTS)
  legato_add_test(NAME sim_leg_errors_test SOURCES tests/test_leg_errors.cpp
                  LIBS legato_sim legato_eval legato_config LABELS unit)
endif()
