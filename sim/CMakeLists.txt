# sim/: running setups. flowlayer_setup is the setup record (which setup, all of its
# parameters), its one TOML binding, and the protocols as setup files
# (datasets/setups/KIND.PROTOCOL.toml); flowlayer_sim is the one driver with the setups' parts of
# a run, checkpoints and beds, snapshots, the run files' setup metadata and progress.
add_library(flowlayer_setup
  setup.cpp
  setup_io.cpp
  datasets_dir.cpp
)
target_include_directories(flowlayer_setup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_setup PUBLIC flowlayer_dem flowlayer_frame
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)
# The datasets an installed program finds beside it (cmake/Install.cmake), else the source tree's.
file(RELATIVE_PATH flowlayer_datasets_rel "/${CMAKE_INSTALL_BINDIR}" "/${FLOWLAYER_INSTALL_DATASETS_DIR}")
target_compile_definitions(flowlayer_setup PRIVATE FLOWLAYER_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets"
  FLOWLAYER_INSTALLED_DATASETS_REL="${flowlayer_datasets_rel}")

add_library(flowlayer_sim
  driver.cpp
  drum_run.cpp
  ledge_run.cpp
  incline_run.cpp
  checkpoint.cpp
  snapshot.cpp
  wall_mesh.cpp
  frame_fields.cpp
  run_meta.cpp
  progress.cpp
  setup_runs.cpp
  provenance.cpp
)
target_include_directories(flowlayer_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_sim PUBLIC flowlayer_dem flowlayer_frame flowlayer_io flowlayer_analysis flowlayer_setup
  PRIVATE flowlayer_build_info fmt::fmt flowlayer_warnings)

# Campaigns: designs of experiments and campaign files (datasets/campaigns/*.toml) expanded into
# runs with resolved setups; prepared runs (task + setup), their execution through the driver and
# their records; the local runner; the report (tables, Plackett–Burman main effects, calibration,
# contour, intersection and Pareto plots through the gnuplot driver of flowlayer_kpi).
add_library(flowlayer_campaign
  campaign/design.cpp
  campaign/campaign_file.cpp
  campaign/json_file.cpp
  campaign/task.cpp
  campaign/record.cpp
  campaign/exec.cpp
  campaign/runner.cpp
  campaign/slurm.cpp
  campaign/report.cpp
  campaign/calibrate.cpp
  campaign/screening.cpp
  campaign/plot_files.cpp
  campaign/calibration_plots.cpp
  campaign/pareto_plot.cpp
  campaign/report_files.cpp
  campaign/adaptive_step.cpp
  campaign/adaptive_campaign.cpp
)
target_include_directories(flowlayer_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_campaign PUBLIC flowlayer_sim flowlayer_setup flowlayer_frame flowlayer_calibration nlohmann_json::nlohmann_json
  PRIVATE flowlayer_kpi flowlayer_diagnose flowlayer_io flowlayer_build_info tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)

# diagnose: the discrepancy loop (sim/diagnose/): the registry of candidate causes, the measured
# side (KPIs with CIs, or frames), the base, sensitivity and extended-model runs as a campaign, the
# ranking and the gain, and the report.
add_library(flowlayer_diagnosis
  diagnose/causes.cpp
  diagnose/measured.cpp
  diagnose/study.cpp
  diagnose/report.cpp
)
target_include_directories(flowlayer_diagnosis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_diagnosis PUBLIC flowlayer_campaign flowlayer_diagnose flowlayer_setup nlohmann_json::nlohmann_json
  PRIVATE flowlayer_kpi flowlayer_io tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)

# export: a setup (and a bed) as an input deck of LIGGGHTS 3.8 or LAMMPS (20220106): the law
# restated in each engine's models, walls as meshes or regions, the fill or the bed, dumps
# flowlayer reads, NOTES.md (doc/export.md). Boost.Math's root finder inverts Tsuji's alpha(e).
add_library(flowlayer_export
  export/model.cpp
  export/data_file.cpp
  export/stl.cpp
  export/schedule_formula.cpp
  export/law_map.cpp
  export/deck_common.cpp
  export/liggghts_deck.cpp
  export/lammps_deck.cpp
  export/notes.cpp
  export/export.cpp
)
target_include_directories(flowlayer_export PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(flowlayer_export SYSTEM PRIVATE ${FLOWLAYER_BOOST_MATH_INCLUDE})
target_link_libraries(flowlayer_export PUBLIC flowlayer_sim flowlayer_setup flowlayer_dem flowlayer_frame
  PRIVATE fmt::fmt flowlayer_warnings)
