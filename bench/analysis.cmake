# Algorithm 1 benchmark: the full sweep (55 intervals x 5 bin widths) per synthetic frame.
add_executable(bench_layer ${CMAKE_CURRENT_LIST_DIR}/bench_layer.cpp)
target_link_libraries(bench_layer PRIVATE flowlayer_analysis benchmark::benchmark flowlayer_warnings)
