# tests/analysis: Algorithm 1, regimes, sweep and hidden-effect tests, synthetic generators.
add_executable(test_analysis
  test_layer.cpp
  test_regimes.cpp
  test_sweep.cpp
  test_synthetic.cpp
)
target_link_libraries(test_analysis PRIVATE flowlayer_analysis GTest::gtest_main flowlayer_warnings)
gtest_discover_tests(test_analysis DISCOVERY_TIMEOUT 30)
