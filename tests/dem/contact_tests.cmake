# Contact-law tests: analytical Hertz/Mindlin solutions, the Chung & Ooi (2011) benchmark
# series, and physical-property tests of fl::dem::hertz_mindlin (dem/contact.hpp).
add_executable(test_contact
  ${CMAKE_CURRENT_LIST_DIR}/test_contact_normal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_contact_oblique.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_contact_properties.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_contact_rolling.cpp
)
target_link_libraries(test_contact PRIVATE flowlayer_dem GTest::gtest_main flowlayer_warnings)
# Prefix so that `ctest -R contact` selects exactly these tests.
gtest_discover_tests(test_contact TEST_PREFIX "contact.")
