# tests/sim: the simulation layer — the one driver for every setup against the step-by-step
# loop, checkpoints and resume per setup.
flowlayer_add_gtest(NAME test_sim PREFIX "sim." DISCOVERY_TIMEOUT 30
  SOURCES
    test_driver.cpp
  LIBS flowlayer_sim flowlayer_io flowlayer_dem
  NO_PRETTY_VALUES
)
