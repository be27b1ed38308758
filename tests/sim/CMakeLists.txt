# tests/sim: the simulation layer — the one driver for every setup against the step-by-step
# loop, checkpoints and resume per setup.
add_executable(test_sim
  test_driver.cpp
)
target_link_libraries(test_sim PRIVATE flowlayer_sim flowlayer_io flowlayer_dem GTest::gtest_main flowlayer_warnings)
gtest_discover_tests(test_sim TEST_PREFIX "sim." DISCOVERY_TIMEOUT 30)
