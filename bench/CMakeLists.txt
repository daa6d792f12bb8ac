# legato-bench: every Google Benchmark of the project in one binary (sources in <folder>/bench/).
add_executable(legato-bench
  ${CMAKE_SOURCE_DIR}/rt_core/estimator/bench/bench_estimator.cpp)
target_link_libraries(legato-bench PRIVATE legato_estimator legato_sim legato_config
                      benchmark::benchmark benchmark::benchmark_main legato_options)
target_compile_definitions(legato-bench PRIVATE LEGATO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
