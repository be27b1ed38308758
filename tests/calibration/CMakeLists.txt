# tests/calibration: response surfaces against analytic functions (bilinear, quadratic, exact and
# brute-force leave-one-out), regions from marching squares against closed-form areas (band,
# triangle, disk, annulus), intersections of hand-built shapes (areas and centroids by hand), and
# main effects of two-level designs (linear responses, pooled t, Lenth's PSE by hand), the
# Gaussian process and the adaptive design on analytic cases, and the adaptive design's run count
# on synthetic noisy surfaces against the 5 x 5 full factorial (AdaptiveMeasurement).
flowlayer_add_gtest(NAME test_calibration PREFIX "calibration."
  SOURCES
    test_surface.cpp
    test_region.cpp
    test_intersection.cpp
    test_main_effects.cpp
    test_gaussian_process.cpp
    test_adaptive.cpp
    test_adaptive_measurement.cpp
  LIBS flowlayer_calibration)
