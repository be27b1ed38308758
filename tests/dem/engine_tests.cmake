add_executable(test_engine
  ${CMAKE_CURRENT_SOURCE_DIR}/test_neighbours.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_walls.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_system.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_factory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_state.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_resolution.cpp
)
target_link_libraries(test_engine PRIVATE flowlayer_dem GTest::gtest_main flowlayer_warnings)
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60)
