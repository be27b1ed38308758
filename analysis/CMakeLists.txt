# Frame model, time window and error type: shared by readers, analyses and tools.
add_library(flowlayer_frame
  frame.cpp
  huge_pages.cpp
  time_window.cpp
  io/error.cpp
)
target_include_directories(flowlayer_frame PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_frame PUBLIC Eigen3::Eigen PRIVATE flowlayer_warnings)

# Readers and writers (run file, LIGGGHTS/LAMMPS dumps, EDEM CSV): see io/CMakeLists.txt.
add_subdirectory(io)

# Algorithm 1, regimes.
include(analysis_sources.cmake)

# KPIs (drum instrument, statistics, measured data): analysis/kpi/.
add_subdirectory(kpi)

# Calibration (response surfaces, CI regions, their intersection): analysis/calibration/.
add_subdirectory(calibration)

# Discrepancy analysis (observables, residuals, attribution): analysis/diagnose/.
add_subdirectory(diagnose)
