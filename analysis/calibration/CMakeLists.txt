# Calibration library: response surfaces of a KPI over a 2-D parameter plane (grid with bilinear
# interpolation, least-squares quadratic), the region where a surface lies inside an interval as
# Boost.Geometry polygons (marching squares), and the intersection of such regions with its
# candidate parameter sets, their overlap (IoU), and the adaptive design: a Gaussian process per
# KPI and the next runs where the intersection's boundary is least certain (doc/calibration.md).
# Boost.Geometry (header-only, Debian libboost-dev) gives the polygons and their operations.
find_path(FLOWLAYER_BOOST_GEOMETRY_INCLUDE boost/geometry.hpp)
if(FLOWLAYER_BOOST_GEOMETRY_INCLUDE)
  set(FLOWLAYER_BOOST_GEOMETRY_FOUND TRUE)
endif()
flowlayer_require(FLOWLAYER_BOOST_GEOMETRY_FOUND libboost-dev "Boost.Geometry headers (polygons)")

add_library(flowlayer_calibration
  surface.cpp
  region.cpp
  intersection.cpp
  main_effects.cpp
  overlap.cpp
  gaussian_process.cpp
  adaptive.cpp
)
target_include_directories(flowlayer_calibration PUBLIC ${PROJECT_SOURCE_DIR})
# region.hpp and intersection.hpp expose Boost.Geometry types, so its include travels with the target.
target_include_directories(flowlayer_calibration SYSTEM PUBLIC ${FLOWLAYER_BOOST_GEOMETRY_INCLUDE})
target_link_libraries(flowlayer_calibration PUBLIC Eigen3::Eigen PRIVATE flowlayer_warnings)
# Boost 1.74's overlay operations (intersection) snap the input to an integer grid unless
# BOOST_GEOMETRY_NO_ROBUSTNESS is defined, which moves results by ~1e-7 of the extent; later Boost
# versions drop that rescaling by default. Public: every translation unit must agree (ODR).
target_compile_definitions(flowlayer_calibration PUBLIC BOOST_GEOMETRY_NO_ROBUSTNESS)
