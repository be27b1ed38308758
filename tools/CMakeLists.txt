add_executable(flowlayer
  main.cpp
  cmd_simulate.cpp
  cmd_analysis.cpp
  cmd_kpi.cpp
  progress.cpp
  snapshot.cpp
)
target_link_libraries(flowlayer PRIVATE flowlayer_dem flowlayer_io flowlayer_analysis CLI11::CLI11 fmt::fmt
  tomlplusplus::tomlplusplus flowlayer_warnings)
# KPI library (drum CoI/dAoR, statistics, measured data) when present.
if(TARGET flowlayer_kpi)
  target_link_libraries(flowlayer PRIVATE flowlayer_kpi)
endif()
