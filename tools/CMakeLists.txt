# Glue between the DEM core and the analysis side (snapshots, setup files, progress):
# a library so tests can use it without the executable.
add_library(flowlayer_sim
  snapshot.cpp
  progress.cpp
  cli_util.cpp
  heap_setup.cpp
  checkpoint.cpp
)
target_include_directories(flowlayer_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_sim PUBLIC flowlayer_dem flowlayer_frame flowlayer_io flowlayer_analysis
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)

add_executable(flowlayer
  main.cpp
  cmd_simulate.cpp
  cmd_analysis.cpp
  cmd_kpi.cpp
  cmd_heap.cpp
)
target_link_libraries(flowlayer PRIVATE flowlayer_sim flowlayer_dem flowlayer_io flowlayer_analysis CLI11::CLI11
  fmt::fmt tomlplusplus::tomlplusplus flowlayer_warnings)
# KPI library (drum CoI/dAoR, statistics, measured data) when present.
if(TARGET flowlayer_kpi)
  target_link_libraries(flowlayer PRIVATE flowlayer_kpi)
endif()
