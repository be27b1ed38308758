add_library(flowlayer_io
  reader_stub.cpp
)
target_include_directories(flowlayer_io PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(flowlayer_io PUBLIC flowlayer_frame PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB flowlayer_warnings)
