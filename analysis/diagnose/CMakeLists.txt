#Discrepancy analysis(doc / diagnose.md) : what a drum run shows(instrument KPIs and spatial
#fields, measured alike on our run files and other codes' snapshots), residuals against measured
#data in units of the combined CI, and the attribution of the residual pattern to candidate
#causes from their sensitivity runs.
add_library(flowlayer_diagnose drum_observables.cpp residuals.cpp attribution.cpp)
    target_include_directories(flowlayer_diagnose PUBLIC ${PROJECT_SOURCE_DIR})
        target_link_libraries(flowlayer_diagnose PUBLIC flowlayer_frame flowlayer_analysis flowlayer_kpi PRIVATE
                                  flowlayer_io fmt::fmt flowlayer_warnings)
