# tests/sim: the simulation layer — the setup record and its one TOML binding (every member
# round-trips, every contact-law field, errors with file/line/key, the files that exist), the
# protocols as setup files (each overlay equals the C++ protocol it replaced), and the one driver
# for every setup (against the step-by-step loop; stopped and resumed against uninterrupted);
# designs of experiments and campaign files (datasets/campaigns); the report of records: Plackett–Burman
# main effects and the contour, intersection and Pareto plots (PNG, SVG); adaptive designs (schema,
# errors, one step on hand-built records).
flowlayer_add_gtest(NAME test_sim PREFIX "sim." DISCOVERY_TIMEOUT 30
  SOURCES
    test_setup_io.cpp
    test_protocols.cpp
    test_driver.cpp
    test_campaign.cpp
    test_calibrate.cpp
    test_campaign_adaptive.cpp
    test_report_plots.cpp
    test_campaign_record.cpp
    test_wall_mesh.cpp
    test_frame_fields.cpp
  LIBS flowlayer_sim flowlayer_campaign flowlayer_kpi flowlayer_setup flowlayer_io flowlayer_dem tomlplusplus::tomlplusplus
    ${HDF5_C_LIBRARIES}
  NO_PRETTY_VALUES
)
target_include_directories(test_sim PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_sim PRIVATE H5_USE_110_API FLOWLAYER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FLOWLAYER_TEST_VERSION="${PROJECT_VERSION}"
  FLOWLAYER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
