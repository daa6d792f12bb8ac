# rt_core/estimator: the math. Eigen only: no OS calls, no I/O, no heap after construction.
add_library(legato_estimator_headers INTERFACE)
target_include_directories(legato_estimator_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legato_estimator_headers INTERFACE Eigen3::Eigen)
# Small fixed-size products (up to 15 x 15 x 15) are evaluated coefficient-wise and unrolled
# instead of through Eigen's blocked GEMM, whose set-up costs more than the product at these
# sizes (measured: the 3-dim Joseph update 0.8 -> see docs/benchmarks.md). Defined for every user
# of the headers so all translation units agree.
target_compile_definitions(legato_estimator_headers INTERFACE EIGEN_GEMM_TO_COEFFBASED_THRESHOLD=64)

file(GLOB LEGATO_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(LEGATO_ESTIMATOR_SOURCES)
  add_library(legato_estimator STATIC ${LEGATO_ESTIMATOR_SOURCES})
  target_link_libraries(legato_estimator PUBLIC legato_estimator_headers PRIVATE legato_options)
endif()

if(LEGATO_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
