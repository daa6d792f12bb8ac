# perception_link/vo: FOVIS-style visual odometry on the perception computer (paper §V-B), with
# OpenCV (libopencv-dev): FAST, pyramids, StereoSGBM depth, image files.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d imgcodecs)

file(GLOB LEGATO_VO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(legato_vo STATIC ${LEGATO_VO_SOURCES})
target_include_directories(legato_vo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(legato_vo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(legato_vo PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PRIVATE yaml-cpp legato_options)

if(LEGATO_BUILD_TESTS)
  foreach(t se3 inlier_clique motion_estimator feature_matching)
    legato_add_test(NAME vo_${t}_test SOURCES tests/test_${t}.cpp LIBS legato_vo LABELS unit)
  endforeach()
endif()

if(LEGATO_BUILD_TESTS)
  # The simulated robot of Experiment 1 and of log2 through the VO (renders ~1200 frames):
  # release only.
  legato_add_test(NAME vo_simulated_test SOURCES tests/test_vo_simulated.cpp
                  LIBS legato_vo legato_sim legato_config LABELS sim)
  # The longest release test (about 3 minutes): ctest starts it first on a fresh clone (COST is
  # its estimate of the seconds; later runs use their measured times).
  set_tests_properties(vo_simulated_test PROPERTIES COST 190)
endif()

if(LEGATO_BUILD_TESTS)
  # KITTI and EuRoC stereo from ../shared/data (skips when absent).
  legato_add_test(NAME vo_realdata_test SOURCES tests/test_vo_realdata.cpp LIBS legato_vo
                  LABELS realdata)
endif()
