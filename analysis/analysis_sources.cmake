add_library(flowlayer_analysis
  analysis_stub.cpp
)
target_include_directories(flowlayer_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_analysis PUBLIC flowlayer_frame PRIVATE flowlayer_warnings)
