# Contact-law tests: analytical Hertz/Mindlin solutions, the Chung & Ooi (2011) benchmark
# series, and physical-property tests of fl::dem::hertz_mindlin (dem/contact.hpp).
# Prefix so that `ctest -R contact` selects exactly these tests. The parameterised cases are
# listed under their generated names (contact.Materials/ChungOoiTest1.<test>/Test1_Glass_SphereOnSphere):
# the parameter value, printed by PrintTo, appears in failure messages, not in ctest's names.
flowlayer_add_gtest(NAME test_contact PREFIX "contact." NO_PRETTY_VALUES
  SOURCES
    test_contact_normal.cpp
    test_contact_oblique.cpp
    test_contact_properties.cpp
    test_contact_rolling.cpp
    test_contact_rolling_models.cpp
    test_contact_cohesion.cpp
  LIBS flowlayer_dem)
# Boost.Math's root finder and minimiser (header-only) solve the cohesive rest and pull-off
# overlaps in test_contact_cohesion.cpp.
target_include_directories(test_contact SYSTEM PRIVATE ${FLOWLAYER_BOOST_MATH_INCLUDE})

# Engine tests: neighbour lists, walls, the system step, factory, state, resolution, SIMD kernel,
# the drum's end plates.
# `ctest -j2` runs two tests at once on the 2-core machines; two 2-thread tests together with
# libgomp's default (spinning) wait took 120 s each instead of 6 s (a spinning waiter holds the
# core its partner needs). Waiting threads sleep in the tests (doc/performance.md).
flowlayer_add_gtest(NAME test_engine DISCOVERY_TIMEOUT 60 ENVIRONMENT "OMP_WAIT_POLICY=passive"
  SOURCES
    test_neighbours.cpp
    test_walls.cpp
    test_system.cpp
    test_factory.cpp
    test_state.cpp
    test_resolution.cpp
    test_simd_kernel.cpp
    test_drum_plates.cpp
    test_force_pass_bits.cpp
  LIBS flowlayer_dem)
