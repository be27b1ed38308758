# Option parsing shared by the verbs (numbers, interval lists, atomic writes) and the analysis
# verbs' reader, setup and Algorithm 1 options: a library so tests and the Python module use
# them without the executable.
add_library(flowlayer_cli
  cli_util.cpp
  analysis_options.cpp
  option_checks.cpp
)
target_include_directories(flowlayer_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_cli PUBLIC flowlayer_frame flowlayer_analysis flowlayer_io CLI11::CLI11 fmt::fmt
  PRIVATE flowlayer_warnings)

add_executable(flowlayer
  main.cpp
  cmd_simulate.cpp
  cmd_layer.cpp
  cmd_sweep.cpp
  cmd_quiver.cpp
  cmd_inspect.cpp
  cmd_regime.cpp
  cmd_kpi.cpp
  cmd_plot.cpp
  cmd_ledge.cpp
  cmd_incline.cpp
  cmd_kpi_heap.cpp
  cmd_campaign.cpp
  cmd_diagnose.cpp
  cmd_export.cpp
  run_control.cpp
)
target_link_libraries(flowlayer PRIVATE flowlayer_cli flowlayer_export flowlayer_build_info flowlayer_campaign flowlayer_diagnosis flowlayer_sim flowlayer_dem flowlayer_io flowlayer_analysis CLI11::CLI11
  fmt::fmt tomlplusplus::tomlplusplus flowlayer_warnings)
# KPI library (drum CoI/dAoR, statistics, measured data).
target_link_libraries(flowlayer PRIVATE flowlayer_kpi)
