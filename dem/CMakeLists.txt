add_library(flowlayer_dem
  material.cpp
  contact.cpp
  particles.cpp
  walls.cpp
  neighbours.cpp
  system.cpp
  force_pass.cpp
  pair_kernels.cpp
  pair_geometry.cpp
  history_transfer.cpp
  wall_reach.cpp
  wall_slots.cpp
  wall_contacts.cpp
  force_schedule.cpp
  thread_buffers.cpp
  integrator.cpp
  stiffest.cpp
  factory.cpp
  state.cpp
  setups/drum.cpp
  setups/ledge.cpp
  setups/incline.cpp
  pair_kernel_avx2.cpp
)
# The AVX2 pair kernel: its own flags, no FMA (the same bits as the portable scalar kernel);
# System uses it only on CPUs that report AVX2 (dem/pair_kernel_simd.hpp).
# (FLOWLAYER_AVX2_KERNEL_FLAGS: set by the top-level CMakeLists.txt where the build has the kernel.)
if(FLOWLAYER_AVX2_KERNEL_FLAGS)
  set_source_files_properties(pair_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "${FLOWLAYER_AVX2_KERNEL_FLAGS}")
  target_compile_definitions(flowlayer_dem PRIVATE FLOWLAYER_HAVE_AVX2_KERNEL)
endif()
target_include_directories(flowlayer_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE flowlayer_warnings)
