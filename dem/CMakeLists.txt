add_library(flowlayer_dem
  material.cpp
  contact.cpp
  particles.cpp
  walls.cpp
  neighbours.cpp
  system.cpp
  factory.cpp
  state.cpp
  setups/drum.cpp
  setups/ledge.cpp
  setups/incline.cpp
)
target_include_directories(flowlayer_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE flowlayer_warnings)
