# Tests of legato_config and legato-config-check (ctest label: unit).
legato_add_test(NAME legato_config_tests
  SOURCES load_examples_test.cpp config_errors_test.cpp drivers_section_test.cpp
          link_section_test.cpp perception_config_test.cpp
  LIBS legato_config
  LABELS unit)

# legato-config-check: exit code and output on a good and a broken file. The check runs in a
# cmake -P script because add_test alone cannot require one exact non-zero exit code.
# CMAKE_CROSSCOMPILING_EMULATOR (e.g. qemu-aarch64) is passed on '|'-separated.
string(REPLACE ";" "|" LEGATO_CONFIG_EMULATOR "${CMAKE_CROSSCOMPILING_EMULATOR}")
function(legato_config_check_test name file expected_exit expected_output)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND}
      "-DTOOL=$<TARGET_FILE:legato-config-check>"
      "-DEMULATOR=${LEGATO_CONFIG_EMULATOR}"
      "-DFILE=${file}"
      "-DEXPECTED_EXIT=${expected_exit}"
      "-DEXPECTED_OUTPUT=${expected_output}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT 60)
endfunction()
add_dependencies(legato_unit_tests legato-config-check)

legato_config_check_test(config_check_cli_hyq config/hyq.yaml 0
  "config/hyq.yaml: ok \\(4 legs, 12 joints\\)")
legato_config_check_test(config_check_cli_hexapod config/examples/hexapod_6x6.yaml 0
  "config/examples/hexapod_6x6.yaml: ok \\(6 legs, 36 joints\\)")
legato_config_check_test(config_check_cli_hyq_canopen config/examples/hyq_canopen.yaml 0
  "config/examples/hyq_canopen.yaml: ok \\(4 legs, 12 joints\\)")
legato_config_check_test(config_check_cli_broken config/loader/tests/data/unknown_key.yaml 2
  "config/loader/tests/data/unknown_key.yaml:12: robot.legs\\[0\\].joints\\[0\\].axsi: unknown key")
legato_config_check_test(config_check_cli_missing_file config/loader/tests/data/no_such_file.yaml 2
  "no_such_file.yaml: cannot open file")
