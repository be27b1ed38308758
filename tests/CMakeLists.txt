include(${PROJECT_SOURCE_DIR}/cmake/FlowlayerTesting.cmake)
# One test executable per module; each subdirectory lists its files (flowlayer_add_gtest).
add_subdirectory(dem)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(tools)
add_subdirectory(kpi)
add_subdirectory(heap)
