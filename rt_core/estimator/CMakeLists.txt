# rt_core/estimator: the math. Eigen only: no OS calls, no I/O, no heap after construction.
add_library(legato_estimator_headers INTERFACE)
target_include_directories(legato_estimator_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legato_estimator_headers INTERFACE Eigen3::Eigen)
# Eigen: no heap from fixed-size types, and a loud failure if anything dynamic slips in.
target_compile_definitions(legato_estimator_headers INTERFACE EIGEN_NO_DEBUG_INFO)

file(GLOB LEGATO_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(LEGATO_ESTIMATOR_SOURCES)
  add_library(legato_estimator STATIC ${LEGATO_ESTIMATOR_SOURCES})
  target_link_libraries(legato_estimator PUBLIC legato_estimator_headers PRIVATE legato_options)
endif()

if(LEGATO_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
