set(EST_TEST_LIBS legato_estimator legato_sim legato_config)
set(EST_TEST_INC ${CMAKE_CURRENT_SOURCE_DIR})

foreach(t kinematics imu_process_model ekf_update contact leg_odometry estimator_scenarios
          bias_modes bad_input consistency_nees refilter leg_odometry_bias mount_levelling
          joint_rate standing_detection)
  legato_add_test(NAME estimator_${t}_test SOURCES test_${t}.cpp LIBS ${EST_TEST_LIBS} LABELS unit)
  target_include_directories(estimator_${t}_test PRIVATE ${EST_TEST_INC})
endforeach()
# The NEES consistency test is statistics over many simulated runs: seconds natively, 160 s under
# ASan and 261 s under qemu-user. Label slow: the ASan and aarch64 presets skip it (its code is
# what every other estimator test runs there); the release preset runs it.
set_tests_properties(estimator_consistency_nees_test PROPERTIES LABELS "unit;slow")
# The longest runs of the re-filtering and bias tests: the bounded path against the on-time
# oracle, the per-tick step bound over a long catch-up, and holding the biases over a walk
# (natively 3.6 of the 6 s and 1.7 of the 2.5 s; under ASan 99 of 147 s and 60 of 89 s; under
# qemu-user the two whole tests took 176 and 61 s). The other cases of both tests run everywhere.
legato_split_long_cases(estimator_refilter_test
  "Refilter.BoundedPathEqualsOnTimeOracle:Refilter.NoTickExceedsOnePlusBStepsAndCatchUpTakesDelayOverBMinusOne")
legato_split_long_cases(estimator_bias_modes_test "BiasModes.HoldKeepsBiasesEstimateTracksThem")

# Counts every heap allocation of the test binary (operator new and malloc are replaced).
legato_add_test(NAME estimator_zero_alloc_test SOURCES test_zero_alloc.cpp support/counting_allocator.cpp
                LIBS ${EST_TEST_LIBS} LABELS unit)
target_include_directories(estimator_zero_alloc_test PRIVATE ${EST_TEST_INC})

# Real data: the EuRoC ADIS16448 at rest (../shared/data/euroc_v1_01_micro).
legato_add_test(NAME estimator_euroc_init_test SOURCES test_euroc_init.cpp LIBS ${EST_TEST_LIBS}
                LABELS realdata)
target_include_directories(estimator_euroc_init_test PRIVATE ${EST_TEST_INC})
