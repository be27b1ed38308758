# tests/sim: the setup record and its one TOML binding (every member round-trips, every
# contact-law field, errors with file/line/key, the files that exist), and the protocols as
# setup files (each overlay equals the C++ protocol it replaces).
add_executable(test_sim
  test_setup_io.cpp
  test_protocols.cpp
)
target_link_libraries(test_sim PRIVATE flowlayer_setup GTest::gtest_main flowlayer_warnings)
target_compile_definitions(test_sim PRIVATE FLOWLAYER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FLOWLAYER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_sim TEST_PREFIX "sim." DISCOVERY_TIMEOUT 30)
