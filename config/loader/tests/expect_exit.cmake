# cmake -DTOOL=.. -DFILE=.. -DEXPECTED_EXIT=.. -DEXPECTED_OUTPUT=<regex> [-DEMULATOR=a|b|c]
#       -P expect_exit.cmake
# Runs "TOOL FILE" (through EMULATOR if set) and fails unless it exits with EXPECTED_EXIT and its
# stdout+stderr match EXPECTED_OUTPUT.
string(REPLACE "|" ";" emulator "${EMULATOR}")
execute_process(COMMAND ${emulator} "${TOOL}" "${FILE}"
  RESULT_VARIABLE exit_code
  OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
message(STATUS "${TOOL} ${FILE} -> exit ${exit_code}:\n${out}")
if(NOT exit_code STREQUAL EXPECTED_EXIT)
  message(FATAL_ERROR "expected exit code ${EXPECTED_EXIT}, got ${exit_code}")
endif()
if(NOT out MATCHES "${EXPECTED_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECTED_OUTPUT}'")
endif()
