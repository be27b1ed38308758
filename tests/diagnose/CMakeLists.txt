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
