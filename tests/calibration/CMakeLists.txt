# tests/calibration: response surfaces against analytic functions (bilinear, quadratic, exact and
# brute-force leave-one-out), regions from marching squares against closed-form areas (band,
# triangle, disk, annulus), intersections of hand-built shapes (areas and centroids by hand), and
# main effects of two-level designs (linear responses, pooled t, Lenth's PSE by hand).
flowlayer_add_gtest(NAME test_calibration PREFIX "calibration."
  SOURCES
    test_surface.cpp
    test_region.cpp
    test_intersection.cpp
    test_main_effects.cpp
  LIBS flowlayer_calibration)
