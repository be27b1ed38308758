# flowlayer_build_info: what this build is (version, commit) and what it compiled with (the
# flags of every translation unit, -march=native or not, the AVX2 pair kernel's own flags),
# for the provenance of run files, beds, checkpoints and campaign records (sim/build_info.hpp).
# Included by the top-level CMakeLists.txt after the global compile options are set. The source
# is generated at build time (cmake/build_info.cmake), so the commit follows the work tree.
get_directory_property(flowlayer_global_options COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" flowlayer_build_type)
set(flowlayer_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${flowlayer_build_type}} ${flowlayer_global_options}")
set(flowlayer_build_info_cpp "${PROJECT_BINARY_DIR}/generated/build_info.cpp")
add_custom_target(flowlayer_build_info_source
  COMMAND ${CMAKE_COMMAND} "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DIN=${PROJECT_SOURCE_DIR}/cmake/build_info.cpp.in"
          "-DOUT=${flowlayer_build_info_cpp}" "-DVERSION=${PROJECT_VERSION}" "-DNATIVE=${FLOWLAYER_NATIVE}"
          "-DFLAGS=${flowlayer_flags}" "-DAVX2_FLAGS=${FLOWLAYER_AVX2_KERNEL_FLAGS}"
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P "${PROJECT_SOURCE_DIR}/cmake/build_info.cmake"
  BYPRODUCTS "${flowlayer_build_info_cpp}"
  COMMENT "Build information (commit)"
  VERBATIM)
add_library(flowlayer_build_info "${flowlayer_build_info_cpp}")
add_dependencies(flowlayer_build_info flowlayer_build_info_source)
target_include_directories(flowlayer_build_info PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_build_info PRIVATE flowlayer_warnings)
