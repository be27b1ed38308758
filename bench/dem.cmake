# DEM benchmarks (run by hand; never part of ctest timing).
#  bench_drum_side: the side-by-side drum benchmark against LIGGGHTS (bench/liggghts/side_by_side.sh).
#  bench_dem:       Google Benchmark kernels (contact law per pair, neighbour build, one full step).
add_executable(bench_drum_side ${CMAKE_CURRENT_LIST_DIR}/drum_side.cpp)
target_link_libraries(bench_drum_side PRIVATE flowlayer_dem flowlayer_io flowlayer_warnings)
if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/bench_dem.cpp)
  add_executable(bench_dem ${CMAKE_CURRENT_LIST_DIR}/bench_dem.cpp)
  target_link_libraries(bench_dem PRIVATE flowlayer_dem benchmark::benchmark flowlayer_warnings)
endif()
