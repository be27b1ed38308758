# Contact-law tests (Chung & Ooi benchmarks and friends) are listed in contact_tests.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/contact_tests.cmake OPTIONAL)
# Engine tests are listed in engine_tests.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/engine_tests.cmake OPTIONAL)
