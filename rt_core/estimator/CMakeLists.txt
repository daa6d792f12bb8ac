# rt_core/estimator: the math. Eigen only: no OS calls, no I/O, no heap after construction.
add_library(legato_estimator_headers INTERFACE)
target_include_directories(legato_estimator_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(legato_estimator_headers INTERFACE Eigen3::Eigen)
# The flags that change the estimator's ABI or its bits travel with its headers to every user,
# also through the installed package (legatoConfig.cmake): the instruction set (Eigen's alignment
# of fixed-size types follows AVX) and no floating-point contraction (the same bits wherever the
# estimator is inlined).
separate_arguments(legato_arch_list UNIX_COMMAND "${LEGATO_ARCH_FLAGS}")
target_compile_options(legato_estimator_headers INTERFACE ${legato_arch_list} -ffp-contract=off)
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
