# tests/io: readers and writers (run file, LIGGGHTS dumps, EDEM CSV, detection, bad-file corpus).
add_executable(test_io
  test_runfile.cpp
  test_liggghts.cpp
  test_edem.cpp
  test_reader.cpp
  test_state_file.cpp
)
target_link_libraries(test_io PRIVATE flowlayer_io ${HDF5_C_LIBRARIES} ZLIB::ZLIB GTest::gtest GTest::gtest_main
  flowlayer_warnings)
target_include_directories(test_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_io PRIVATE FLOWLAYER_IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  H5_USE_110_API)
gtest_discover_tests(test_io TEST_PREFIX "io." DISCOVERY_TIMEOUT 60)
