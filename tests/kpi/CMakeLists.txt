# tests/kpi: drum KPIs on synthetic beds with known interfaces, fits, statistics (Student t,
# Table 11/12 checks), the measured-data loader, the plot driver and the kpi/plot verbs.
add_executable(test_kpi
  test_drum.cpp
  test_fit.cpp
  test_stats.cpp
  test_measured.cpp
  test_plot.cpp
  test_cli_kpi.cpp
  test_heap_kpi.cpp
)
target_link_libraries(test_kpi PRIVATE flowlayer_kpi flowlayer_io GTest::gtest_main flowlayer_warnings)
target_compile_definitions(test_kpi PRIVATE
  FLOWLAYER_EXE="$<TARGET_FILE:flowlayer>"
  FLOWLAYER_MEASURED="${PROJECT_SOURCE_DIR}/datasets/measured")
add_dependencies(test_kpi flowlayer)
gtest_discover_tests(test_kpi TEST_PREFIX "kpi." DISCOVERY_TIMEOUT 30)
