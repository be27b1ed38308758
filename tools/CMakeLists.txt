# Glue between the DEM core and the analysis side (snapshots, checkpoints, progress):
# a library so tests can use it without the executable.
add_library(flowlayer_sim
  snapshot.cpp
  progress.cpp
  cli_util.cpp
  heap_setup.cpp
  checkpoint.cpp
  ${PROJECT_SOURCE_DIR}/sim/driver.cpp
  ${PROJECT_SOURCE_DIR}/sim/drum_run.cpp
  ${PROJECT_SOURCE_DIR}/sim/ledge_run.cpp
  ${PROJECT_SOURCE_DIR}/sim/incline_run.cpp
)
target_include_directories(flowlayer_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_sim PUBLIC flowlayer_dem flowlayer_frame flowlayer_io flowlayer_analysis flowlayer_setup
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)

add_executable(flowlayer
  main.cpp
  cmd_simulate.cpp
  cmd_analysis.cpp
  cmd_kpi.cpp
  cmd_heap.cpp
  run_control.cpp
)
target_link_libraries(flowlayer PRIVATE flowlayer_sim flowlayer_dem flowlayer_io flowlayer_analysis CLI11::CLI11
  fmt::fmt tomlplusplus::tomlplusplus flowlayer_warnings)
# KPI library (drum CoI/dAoR, statistics, measured data).
target_link_libraries(flowlayer PRIVATE flowlayer_kpi)
