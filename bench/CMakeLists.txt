# legato-bench: every Google Benchmark of the project in one binary (sources in <folder>/bench/).
file(GLOB LEGATO_BENCH_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/rt_core/estimator/bench/*.cpp
  ${CMAKE_SOURCE_DIR}/hil_tests/sim/bench/*.cpp
  ${CMAKE_SOURCE_DIR}/offline/bench/*.cpp
  ${CMAKE_SOURCE_DIR}/perception_link/link/bench/*.cpp)
if(LEGATO_BUILD_PERCEPTION)
  file(GLOB LEGATO_VO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/perception_link/vo/bench/*.cpp
       ${CMAKE_SOURCE_DIR}/perception_link/aicp/bench/*.cpp)
  list(APPEND LEGATO_BENCH_SOURCES ${LEGATO_VO_BENCH_SOURCES})
endif()
add_executable(legato-bench ${LEGATO_BENCH_SOURCES})
target_link_libraries(legato-bench PRIVATE legato_estimator legato_sim legato_config legato_link legato_runtime
                      legato_offline
                      benchmark::benchmark benchmark::benchmark_main legato_options)
target_compile_definitions(legato-bench PRIVATE LEGATO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(LEGATO_BUILD_PERCEPTION)
  target_link_libraries(legato-bench PRIVATE legato_vo legato_aicp)
endif()
