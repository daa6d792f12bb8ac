# perception_link/app: legato-perception, the perception computer's program: image sources, the
# VO, the state stream as its prior, windows out over the link; the LIDAR's lines placed with the
# state stream, AICP, aligned sweeps out over the link.
file(GLOB LEGATO_PERCEPTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(legato_perception STATIC ${LEGATO_PERCEPTION_SOURCES})
target_include_directories(legato_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legato_perception PUBLIC legato_vo legato_aicp legato_wire
                      PRIVATE legato_options)

add_executable(legato-perception tools/legato_perception_main.cpp)
target_link_libraries(legato-perception PRIVATE legato_perception legato_link legato_config
                      legato_options)

if(LEGATO_BUILD_TESTS)
  legato_add_test(NAME perception_state_prior_test SOURCES tests/test_state_prior_buffer.cpp
                  LIBS legato_perception LABELS unit)
  legato_add_test(NAME perception_vo_wire_test SOURCES tests/test_vo_wire.cpp
                  LIBS legato_perception LABELS unit)
  # Bad input on a recorded sequence (legato-sim record): release only.
  add_test(NAME perception_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_cli.sh
           $<TARGET_FILE:legato-perception> $<TARGET_FILE:legato-sim>)
  set_tests_properties(perception_cli_test PROPERTIES LABELS sim TIMEOUT 300)
  # AICP on a recorded dataset with pose files (true, drifting, with a gap); broken LIDAR files.
  add_test(NAME perception_aicp_cli_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_aicp_cli.sh
           $<TARGET_FILE:legato-perception> $<TARGET_FILE:legato-sim>)
  set_tests_properties(perception_aicp_cli_test PROPERTIES LABELS sim TIMEOUT 300)
  # The simulator's live camera stream (legato-sim play --camera-stream over cannelloni/UDP).
  add_test(NAME perception_live_stream_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_live_stream.sh
           $<TARGET_FILE:legato-perception> $<TARGET_FILE:legato-sim> ${CMAKE_SOURCE_DIR})
  set_tests_properties(perception_live_stream_test PROPERTIES LABELS sim TIMEOUT 300)
endif()
