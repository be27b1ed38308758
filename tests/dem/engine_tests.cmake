add_executable(test_engine
  ${CMAKE_CURRENT_SOURCE_DIR}/test_neighbours.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_walls.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_system.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_factory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_state.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_resolution.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_simd_kernel.cpp
)
target_link_libraries(test_engine PRIVATE flowlayer_dem GTest::gtest_main flowlayer_warnings)
# `ctest -j2` runs two tests at once on the 2-core machines; two 2-thread tests together with
# libgomp's default (spinning) wait took 120 s each instead of 6 s (a spinning waiter holds the
# core its partner needs). Waiting threads sleep in the tests (doc/performance.md).
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
