# tests/diagnose: observables on synthetic beds, residuals and the ranking on hand-built numbers,
# the registry of causes; and the tests that hide an effect in DEM data (test_hidden_effect.cpp).
flowlayer_add_gtest(NAME test_diagnose PREFIX "diagnose." DISCOVERY_TIMEOUT 30
  SOURCES
    test_attribution.cpp
    test_drum_observables.cpp
    test_causes.cpp
    test_measured_frames.cpp
  LIBS flowlayer_diagnose flowlayer_diagnosis flowlayer_setup flowlayer_io)
target_compile_definitions(test_diagnose PRIVATE FLOWLAYER_MEASURED="${PROJECT_SOURCE_DIR}/datasets/measured")

flowlayer_add_gtest(NAME test_hidden_effect PREFIX "diagnose." DISCOVERY_TIMEOUT 30
  ENVIRONMENT "OMP_WAIT_POLICY=passive"
  SOURCES test_hidden_effect.cpp
  LIBS nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_compile_definitions(test_hidden_effect PRIVATE
  FLOWLAYER_EXE="$<TARGET_FILE:flowlayer>"
  FLOWLAYER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_hidden_effect flowlayer)

# The full hidden-effect set: every cause type over several seeds (minutes), opt-in.
if(FLOWLAYER_LONG_TESTS)
  add_test(NAME diagnose.hidden_effect_full
    COMMAND test_hidden_effect --gtest_also_run_disabled_tests --gtest_filter=HiddenEffect.DISABLED_*)
  set_tests_properties(diagnose.hidden_effect_full PROPERTIES LABELS long TIMEOUT 3600
    ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()

# The diagnosis loop on a stand-in for the incline's DEM (straight lines, no heap at low wall
# friction) run through the campaign runner: models whose runs fail.
add_executable(fake_incline fake_incline.cpp)
target_link_libraries(fake_incline PRIVATE flowlayer_campaign tomlplusplus::tomlplusplus)
flowlayer_add_gtest(NAME test_diagnose_loop PREFIX "diagnose." DISCOVERY_TIMEOUT 30
  SOURCES test_failed_models.cpp
  LIBS flowlayer_diagnosis flowlayer_setup)
target_compile_definitions(test_diagnose_loop PRIVATE FAKE_INCLINE_EXE="$<TARGET_FILE:fake_incline>")
add_dependencies(test_diagnose_loop fake_incline)
