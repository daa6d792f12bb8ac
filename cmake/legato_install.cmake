# The installed package: headers, static libraries and legatoConfig.cmake, so that a program
# outside this tree links the same estimator (find_package(legato CONFIG)). Targets:
#   legato::estimator    the estimator (rt_core/estimator), with the flags that change its ABI
#   legato::robot_config the robot and estimator sections of a YAML config (robot_config.hpp)
#   legato::eval         the trajectory metrics (DDT eq. 10, ATE, RPE, TUM files)
#   legato::offline      the dataset reader and the offline run of legato-estimate
# Nothing of the drivers, the link, the VO or AICP is installed with them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(legato_estimator_headers PROPERTIES EXPORT_NAME estimator_headers)
set_target_properties(legato_estimator PROPERTIES EXPORT_NAME estimator)
set_target_properties(legato_robot_config PROPERTIES EXPORT_NAME robot_config)
set_target_properties(legato_eval PROPERTIES EXPORT_NAME eval)
set_target_properties(legato_offline PROPERTIES EXPORT_NAME offline)
set_target_properties(legato_options PROPERTIES EXPORT_NAME options)
if(TARGET yaml-cpp AND NOT CMAKE_CROSSCOMPILING)
  install(TARGETS legato_estimator_headers legato_estimator legato_robot_config legato_eval
                  legato_offline legato_options
          EXPORT legatoTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/rt_core/estimator/include/legato/estimator
                    ${PROJECT_SOURCE_DIR}/hil_tests/eval/include/legato/eval
                    ${PROJECT_SOURCE_DIR}/offline/include/legato/offline
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/legato)
  install(FILES ${PROJECT_SOURCE_DIR}/config/loader/include/legato/config/robot_config.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/legato/config)
  install(EXPORT legatoTargets NAMESPACE legato:: FILE legatoTargets.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legato)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/legatoConfig.cmake.in
    ${CMAKE_BINARY_DIR}/legatoConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legato)
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/legatoConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_BINARY_DIR}/legatoConfig.cmake ${CMAKE_BINARY_DIR}/legatoConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/legato)
  # The programs of the offline job and the plots they draw.
  install(TARGETS legato-estimate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/legato-import DESTINATION ${CMAKE_INSTALL_BINDIR})
  # Bringing up a new robot (docs/new_robot.md): its robot: section from its URDF or xacro.
  if(TARGET legato-urdf)
    install(TARGETS legato-urdf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/legato-xacro DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(FILES ${PROJECT_SOURCE_DIR}/hil_tests/eval/plot_run.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/legato)
endif()
