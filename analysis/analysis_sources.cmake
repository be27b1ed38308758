# Algorithm 1 (flowing layer), regimes (inertial number, drum Froude numbers) and the seeded
# synthetic frames used by tests and benchmarks.
add_library(flowlayer_analysis
  layer.cpp
  regimes.cpp
  synthetic.cpp
  heap.cpp
  frame_stats.cpp
)
target_include_directories(flowlayer_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_analysis PUBLIC flowlayer_frame PRIVATE flowlayer_warnings)
