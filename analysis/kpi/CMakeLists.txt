# KPI library: the GranuDrum-style drum KPIs (cohesive index, dynamic angle, free surface), the
# heap KPIs of the ledge and inclined surface tests (sAoR, Psi_1, Psi_3, discharge history),
# statistics (mean +- 95 % CI with Student t, relative error, CI checks), the measured-data
# loader (datasets/measured/) and the gnuplot driver used by `flowlayer plot`.
# Boost.Math (header-only, Debian libboost-dev) gives the Student-t quantile.
find_path(FLOWLAYER_BOOST_MATH_INCLUDE boost/math/distributions/students_t.hpp)
if(FLOWLAYER_BOOST_MATH_INCLUDE)
  set(FLOWLAYER_BOOST_MATH_FOUND TRUE)
endif()
flowlayer_require(FLOWLAYER_BOOST_MATH_FOUND libboost-dev "Boost.Math headers (Student-t quantile)")

add_library(flowlayer_kpi
  stats.cpp
  measured.cpp
  drum.cpp
  fit.cpp
  csv_table.cpp
  plot.cpp
  plot_layer.cpp
  plot_style.cpp
  heap.cpp
  heap_run.cpp
  compare.cpp
  drum_run.cpp
)
target_include_directories(flowlayer_kpi PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(flowlayer_kpi SYSTEM PRIVATE ${FLOWLAYER_BOOST_MATH_INCLUDE})
target_link_libraries(flowlayer_kpi
  PUBLIC flowlayer_frame flowlayer_analysis flowlayer_dem
  PRIVATE flowlayer_io flowlayer_setup tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)
