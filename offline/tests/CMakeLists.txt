# The dataset reader (unit), legato-estimate and legato-import on recorded logs (label offline),
# the bag round trip, the installed package built by a consumer outside the tree, and the real
# iCub log (realdata: skipped with a message without ../shared/data).
legato_add_test(NAME offline_dataset_reader_test SOURCES test_dataset_reader.cpp
                LIBS legato_offline LABELS unit)

set(offline_env "PYTHON=/usr/bin/python3;LEGATO_BIN=${CMAKE_BINARY_DIR}/bin"
    "LEGATO_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "LEGATO_SHARED_DIR=${LEGATO_SHARED_DIR}")
if(LEGATO_BUILD_PERCEPTION)  # legato-sim records the logs these tests read
  add_test(NAME offline_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_estimate_cli.sh)
  set_tests_properties(offline_cli_test PROPERTIES LABELS offline ENVIRONMENT "${offline_env}"
                       TIMEOUT 600)
  add_test(NAME offline_import_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_import.sh)
  set_tests_properties(offline_import_test PROPERTIES LABELS offline ENVIRONMENT "${offline_env}"
                       TIMEOUT 600 SKIP_RETURN_CODE 77)
  add_test(NAME offline_consumer_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_consumer.sh)
  set_tests_properties(offline_consumer_test PROPERTIES LABELS offline
                       ENVIRONMENT "${offline_env};LEGATO_BUILD_DIR=${CMAKE_BINARY_DIR}"
                       TIMEOUT 900)
endif()
add_test(NAME offline_icub_realdata_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_icub.sh)
set_tests_properties(offline_icub_realdata_test PROPERTIES LABELS "realdata;offline"
                     ENVIRONMENT "${offline_env}" SKIP_RETURN_CODE 77 TIMEOUT 300)
