# hil_tests/sim: the simulated robot, world and sensors (the embedded default dataset).
file(GLOB LEGATO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(legato_sim STATIC ${LEGATO_SIM_SOURCES})
target_include_directories(legato_sim PUBLIC include)
target_link_libraries(legato_sim PUBLIC legato_estimator PRIVATE legato_options)

# legato-sim runs the VO and AICP (the IMU-LO-VO and -AICP rows): it is built with the
# perception programs (OpenCV, PCL).
if(LEGATO_BUILD_PERCEPTION)
  add_executable(legato-sim tools/legato_sim_main.cpp tools/run_scenario.cpp tools/run_aicp.cpp
                 tools/run_report.cpp tools/play_can.cpp tools/compare_hil.cpp)
  target_link_libraries(legato-sim PRIVATE legato_sim legato_eval legato_config legato_drivers
                        legato_vo legato_aicp legato_options)
  target_compile_definitions(legato-sim PRIVATE LEGATO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

if(LEGATO_BUILD_TESTS)
  # Experiment 1 through the estimator for 300 s per IMU: release only (label sim).
  legato_add_test(NAME sim_leg_errors_test SOURCES tests/test_leg_errors.cpp
                  LIBS legato_sim legato_eval legato_config LABELS sim)
  if(LEGATO_BUILD_PERCEPTION)
    add_test(NAME sim_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_cli.sh
             $<TARGET_FILE:legato-sim>)
    set_tests_properties(sim_cli_test PROPERTIES LABELS sim COST 90)
  endif()
  # World geometry, camera and LIDAR against closed-form geometry.
  legato_add_test(NAME sim_simulator_test SOURCES tests/test_simulator.cpp
                  LIBS legato_sim legato_config LABELS unit)
  legato_add_test(NAME sim_dataset_test SOURCES tests/test_dataset.cpp
                  LIBS legato_sim legato_config LABELS unit)
  # legato-sim play's prepared runs (src/prepared_play.cpp): saved and loaded back.
  legato_add_test(NAME sim_prepared_play_test SOURCES tests/test_prepared_play.cpp
                  LIBS legato_sim LABELS unit)
  foreach(t world stereo_camera spinning_lidar)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.cpp)
      legato_add_test(NAME sim_${t}_test SOURCES tests/test_${t}.cpp LIBS legato_sim LABELS unit)
    endif()
  endforeach()
endif()
