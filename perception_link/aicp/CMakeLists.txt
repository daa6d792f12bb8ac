# perception_link/aicp: Auto-tuned ICP on the perception computer (paper §V-C), with PCL
# (libpcl-dev): voxel grid, normals, kd-tree matching. Found through pkg-config, module by
# module: PCLConfig.cmake loads all of VTK, whose MPI targets need the C language.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LEGATO_PCL REQUIRED IMPORTED_TARGET pcl_common>=1.10 pcl_kdtree pcl_search
                  pcl_features pcl_filters)

file(GLOB LEGATO_AICP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(legato_aicp STATIC ${LEGATO_AICP_SOURCES})
target_include_directories(legato_aicp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legato_aicp PUBLIC legato_estimator_headers Eigen3::Eigen
                      PkgConfig::LEGATO_PCL PRIVATE legato_options)
target_link_libraries(legato_aicp PRIVATE yaml-cpp)
target_compile_definitions(legato_aicp PUBLIC PCL_NO_PRECOMPILE)

if(LEGATO_BUILD_TESTS)
  legato_add_test(NAME aicp_icp_test SOURCES tests/test_icp.cpp LIBS legato_aicp LABELS unit)
  legato_add_test(NAME aicp_cloud_filters_test SOURCES tests/test_cloud_filters.cpp
                  LIBS legato_aicp LABELS unit)
  legato_add_test(NAME aicp_odometry_track_test SOURCES tests/test_odometry_track.cpp
                  LIBS legato_aicp LABELS unit)
  legato_add_test(NAME aicp_lidar_dataset_test SOURCES tests/test_lidar_dataset.cpp
                  LIBS legato_aicp LABELS unit)
  # The simulator's LIDAR in the paper's arenas: overlap down to 11 %, a corridor, wrong guesses.
  # And the LIDAR of a dataset the simulator records, read back (the format both sides follow).
  legato_add_test(NAME aicp_sim_arena_test
                  SOURCES tests/test_aicp_sim_arena.cpp tests/test_lidar_dataset_sim.cpp
                  LIBS legato_aicp legato_sim legato_config LABELS sim)
  set_tests_properties(aicp_sim_arena_test PROPERTIES COST 70)
  # Real scans from ../shared/data/libpointmatcher_clouds (skips when absent).
  legato_add_test(NAME aicp_realdata_test SOURCES tests/test_aicp_realdata.cpp LIBS legato_aicp
                  LABELS realdata)
endif()
