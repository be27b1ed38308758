# tests/heap: the ledge and inclined surface tests — heap KPIs on synthetic surfaces (line fit
# with noise, the Psi_3 window, the full-heap window, discharge angles, CI), the setups'
# kinematics (hatch, tilt), setup files, and two small reduced runs (a ledge heap; mass
# conservation through an inclined surface slice).
add_executable(test_heap
  test_heap_kpi.cpp
  test_heap_setups.cpp
  test_heap_runs.cpp
)
target_link_libraries(test_heap PRIVATE flowlayer_analysis flowlayer_sim flowlayer_dem GTest::gtest_main
  flowlayer_warnings)
target_compile_definitions(test_heap PRIVATE FLOWLAYER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_heap TEST_PREFIX "heap." DISCOVERY_TIMEOUT 30)
