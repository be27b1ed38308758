# Google Benchmark programs (run by hand; never part of ctest timing).
include(${CMAKE_CURRENT_SOURCE_DIR}/analysis.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/dem.cmake OPTIONAL)
