# tests/kpi: drum KPIs on synthetic beds with known interfaces, fits, statistics (Student t,
# Table 11/12 checks), the measured-data loader, the plot driver and the kpi/plot verbs.
flowlayer_add_gtest(NAME test_kpi PREFIX "kpi." DISCOVERY_TIMEOUT 30
  SOURCES
    test_drum.cpp
    test_fit.cpp
    test_stats.cpp
    test_measured.cpp
    test_plot.cpp
    test_cli_kpi.cpp
    test_heap_kpi.cpp
    test_drum_run.cpp
  LIBS flowlayer_kpi flowlayer_io flowlayer_sim flowlayer_setup)
target_compile_definitions(test_kpi PRIVATE
  FLOWLAYER_EXE="$<TARGET_FILE:flowlayer>"
  FLOWLAYER_MEASURED="${PROJECT_SOURCE_DIR}/datasets/measured")
add_dependencies(test_kpi flowlayer)
