# `cmake --install BUILD --prefix P`: the CLI (P/bin/flowlayer), the libraries (static) with their
# public headers (P/include/flowlayer/dem/..., analysis/..., sim/..., tools/cli_util.hpp; the
# include root for "dem/vec.hpp" is P/include/flowlayer), and the datasets the programs read at
# run time (P/share/flowlayer/datasets: setups/, the campaign files, measured/), which the
# installed program finds from its own path (sim/datasets_dir.hpp), from any working directory.
# Included by the top-level CMakeLists.txt after the targets exist; FLOWLAYER_INSTALL_DATASETS_DIR
# is set there before the subdirectories (sim/ compiles it in).
install(TARGETS flowlayer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS flowlayer_dem flowlayer_frame flowlayer_io flowlayer_analysis flowlayer_kpi flowlayer_calibration
                flowlayer_diagnose flowlayer_setup flowlayer_sim flowlayer_campaign flowlayer_diagnosis flowlayer_cli
                flowlayer_build_info
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY dem analysis sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flowlayer
        FILES_MATCHING PATTERN "*.hpp" PATTERN "detail" EXCLUDE)
install(FILES tools/cli_util.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flowlayer/tools)
install(DIRECTORY datasets/setups datasets/measured DESTINATION ${FLOWLAYER_INSTALL_DATASETS_DIR})
install(DIRECTORY datasets/campaigns/ DESTINATION ${FLOWLAYER_INSTALL_DATASETS_DIR}/campaigns
        FILES_MATCHING PATTERN "*.toml" PATTERN "drum_calibration" EXCLUDE)
