# tests/analysis: Algorithm 1, regimes, sweep and hidden-effect tests, synthetic generators.
flowlayer_add_gtest(NAME test_analysis DISCOVERY_TIMEOUT 30
  SOURCES
    test_layer.cpp
    test_regimes.cpp
    test_sweep.cpp
    test_synthetic.cpp
    test_frame_stats.cpp
  LIBS flowlayer_analysis)
