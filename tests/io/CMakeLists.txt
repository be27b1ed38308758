# tests/io: readers and writers (run file, LIGGGHTS dumps, EDEM CSV, detection, series, bad-file corpus).
flowlayer_add_gtest(NAME test_io PREFIX "io." DISCOVERY_TIMEOUT 60
  SOURCES
    test_runfile.cpp
    test_liggghts.cpp
    test_dump_blocks.cpp
    test_edem.cpp
    test_reader.cpp
    test_state_file.cpp
    test_corrupt_hdf5.cpp
    test_provenance.cpp
    test_series.cpp
    test_xdmf.cpp
    test_global_heap.cpp
  LIBS flowlayer_io ${HDF5_C_LIBRARIES} ZLIB::ZLIB GTest::gtest)
target_include_directories(test_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_io PRIVATE FLOWLAYER_IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  H5_USE_110_API)

# The XDMF sidecar in ParaView's three XDMF readers (pvpython, headless); skipped (exit 77) where
# ParaView is not installed. Label `paraview`: ctest -L paraview.
add_test(NAME io.paraview_xdmf
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/paraview_xdmf.sh $<TARGET_FILE:flowlayer> ${PROJECT_SOURCE_DIR})
set_tests_properties(io.paraview_xdmf PROPERTIES LABELS paraview SKIP_RETURN_CODE 77 TIMEOUT 300)
