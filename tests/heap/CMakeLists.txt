# tests/heap: the ledge and inclined surface tests — heap KPIs on synthetic surfaces (line fit
# with noise, the Psi_3 window, the full-heap window, discharge angles, CI), the setups'
# kinematics (hatch, tilt), setup files, and two small reduced runs (a ledge heap; mass
# conservation through an inclined surface slice), and `flowlayer kpi incline` on a run file
# with known surfaces.
flowlayer_add_gtest(NAME test_heap PREFIX "heap." DISCOVERY_TIMEOUT 30
  SOURCES
    test_heap_kpi.cpp
    test_heap_setups.cpp
    test_heap_runs.cpp
    test_heap_cli.cpp
    test_heap_foreign_cli.cpp
    test_heap_resume_cli.cpp
  LIBS flowlayer_analysis flowlayer_sim flowlayer_dem)
target_compile_definitions(test_heap PRIVATE FLOWLAYER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FLOWLAYER_EXE="$<TARGET_FILE:flowlayer>")
add_dependencies(test_heap flowlayer)
