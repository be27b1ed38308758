# The setup record (which setup, all of its parameters), its one TOML binding, and the
# protocols as setup files (datasets/setups/KIND.PROTOCOL.toml).
add_library(flowlayer_setup
  setup.cpp
  setup_io.cpp
)
target_include_directories(flowlayer_setup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_setup PUBLIC flowlayer_dem flowlayer_frame
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)
target_compile_definitions(flowlayer_setup PRIVATE FLOWLAYER_SETUPS_DIR="${PROJECT_SOURCE_DIR}/datasets/setups")

# Designs of experiments and campaign files (datasets/campaigns/*.toml): every run of a
# campaign with its resolved setup.
add_library(flowlayer_campaign
  campaign/design.cpp
  campaign/campaign_file.cpp
)
target_include_directories(flowlayer_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flowlayer_campaign PUBLIC flowlayer_setup flowlayer_frame
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt flowlayer_warnings)
target_compile_definitions(flowlayer_campaign PRIVATE
  FLOWLAYER_CAMPAIGNS_DIR="${PROJECT_SOURCE_DIR}/datasets/campaigns")
