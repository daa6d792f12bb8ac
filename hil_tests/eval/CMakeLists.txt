# hil_tests/eval: metrics of estimated trajectories against ground truth.
add_library(legato_eval STATIC src/drift.cpp src/ddt.cpp src/trajectory_errors.cpp)
target_include_directories(legato_eval PUBLIC include)
target_link_libraries(legato_eval PUBLIC legato_estimator_headers PRIVATE legato_options)
if(LEGATO_BUILD_TESTS)
  legato_add_test(NAME eval_drift_test SOURCES tests/test_drift.cpp LIBS legato_eval LABELS unit)
  legato_add_test(NAME eval_ddt_test SOURCES tests/test_ddt.cpp LIBS legato_eval LABELS unit)
  legato_add_test(NAME eval_trajectory_errors_test SOURCES tests/test_trajectory_errors.cpp
                  LIBS legato_eval LABELS unit)
endif()
