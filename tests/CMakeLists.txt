include(GoogleTest)
# One test executable per module; each subdirectory lists its files.
add_subdirectory(dem)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(tools)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kpi/CMakeLists.txt)
  add_subdirectory(kpi)
endif()
