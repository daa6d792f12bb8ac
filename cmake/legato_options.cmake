# Compile options shared by every legato target: warnings as errors, a fixed instruction-set
# target (never -march=native) and no floating-point contraction, so that the estimator gives the
# same bits wherever it is inlined (RT binary, replay, tests).
set(LEGATO_ARCH_FLAGS "" CACHE STRING "Instruction-set flags, e.g. -march=x86-64-v3")

add_library(legato_options INTERFACE)
target_compile_options(legato_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
  -Wimplicit-fallthrough -Werror
  -ffp-contract=off
  ${LEGATO_ARCH_FLAGS})
# Eigen's own headers trip -Wnull-dereference with GCC 12 at -O3 inside fixed-size products.
target_compile_options(legato_options INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>)

if(LEGATO_SANITIZE)
  target_compile_options(legato_options INTERFACE -fsanitize=${LEGATO_SANITIZE}
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(legato_options INTERFACE -fsanitize=${LEGATO_SANITIZE})
endif()

# legato_unit_tests: every executable a test labelled unit runs, and nothing else. The asan and
# aarch64 presets build only this target (their test presets run only the unit label), which
# keeps the perception tools, the simulator's programs and the benchmarks out of those builds.
if(NOT TARGET legato_unit_tests)
  add_custom_target(legato_unit_tests)
endif()

# legato_add_test(NAME name SOURCES ... LIBS ... LABELS ...)
function(legato_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main legato_options)
  target_compile_definitions(${T_NAME} PRIVATE
    LEGATO_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LEGATO_SHARED_DIR="${LEGATO_SHARED_DIR}")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
  if("unit" IN_LIST T_LABELS)
    add_dependencies(legato_unit_tests ${T_NAME})
  endif()
endfunction()
