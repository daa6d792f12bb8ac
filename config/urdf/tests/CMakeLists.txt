# The URDF import: bad input refused naming the link or joint, rpy written and read back, and
# the imported legs (through legato's YAML and config loader) against KDL on random joint angles
# (foot positions, orientations and Jacobians to 1e-9): our own hexapod and biped (unit), the
# real iCub and HyQ descriptions of ../shared/data (realdata; HyQ's xacro expanded by
# legato-xacro by the test first; skipped with a message without the data).
# Debian's kdl_parser.pc requires ROS's rosconsole and urdf packages, which Debian does not
# ship: the library and KDL are found directly.
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)

set(urdf_test_libs legato_urdf_import legato_robot_config legato_estimator
    ${KDL_PARSER_LIBRARY} PkgConfig::OROCOS_KDL PkgConfig::URDFDOM)
legato_add_test(NAME urdf_import_test SOURCES test_urdf_import.cpp kdl_reference.cpp
                LIBS ${urdf_test_libs} LABELS unit)
target_include_directories(urdf_import_test PRIVATE ${KDL_PARSER_INCLUDE_DIR})
target_compile_definitions(urdf_import_test PRIVATE
  LEGATO_URDF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

legato_add_test(NAME urdf_realdata_test SOURCES test_urdf_realdata.cpp kdl_reference.cpp
                LIBS ${urdf_test_libs} LABELS realdata)
target_include_directories(urdf_realdata_test PRIVATE ${KDL_PARSER_INCLUDE_DIR})
target_compile_definitions(urdf_realdata_test PRIVATE
  LEGATO_SHARED_DATA="${LEGATO_SHARED_DIR}/data"
  LEGATO_XACRO="${CMAKE_BINARY_DIR}/bin/legato-xacro"
  LEGATO_HYQ_URDF="${CMAKE_CURRENT_BINARY_DIR}/hyq.urdf")
# legato-urdf and legato-xacro as a user types them.
add_test(NAME urdf_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_urdf_cli.sh)
set_tests_properties(urdf_cli_test PROPERTIES LABELS tools
  ENVIRONMENT "LEGATO_BIN=${CMAKE_BINARY_DIR}/bin;LEGATO_SOURCE_DIR=${PROJECT_SOURCE_DIR};LEGATO_SHARED_DIR=${LEGATO_SHARED_DIR}")
