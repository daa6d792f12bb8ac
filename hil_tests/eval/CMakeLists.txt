# hil_tests/eval: metrics of estimated trajectories against ground truth.
add_library(legato_eval STATIC src/drift.cpp src/ddt.cpp src/trajectory_errors.cpp
            src/run_output.cpp)
target_include_directories(legato_eval PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_link_libraries(legato_eval PUBLIC legato_estimator_headers PRIVATE legato_options)
if(LEGATO_BUILD_TESTS)
  legato_add_test(NAME eval_drift_test SOURCES tests/test_drift.cpp LIBS legato_eval LABELS unit)
  legato_add_test(NAME eval_ddt_test SOURCES tests/test_ddt.cpp LIBS legato_eval LABELS unit)
  legato_add_test(NAME eval_trajectory_errors_test SOURCES tests/test_trajectory_errors.cpp
                  LIBS legato_eval LABELS unit)
  # The plots of a run (matplotlib from Debian's python3; skipped with 77 when it is missing).
  add_test(NAME eval_plot_run_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_plot_run.sh)
  set_tests_properties(eval_plot_run_test PROPERTIES LABELS sim SKIP_RETURN_CODE 77
                       ENVIRONMENT "PYTHON=/usr/bin/python3")
  # Experiment 2's table beside the paper's Fig. 10 (make demo's logs).
  add_test(NAME eval_fig10_table_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_fig10_table.sh)
  set_tests_properties(eval_fig10_table_test PROPERTIES LABELS sim SKIP_RETURN_CODE 77
                       ENVIRONMENT "PYTHON=/usr/bin/python3")
endif()
