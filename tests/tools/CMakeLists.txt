# tests/tools: the built `flowlayer` executable on hand-written snapshots, series of them and bad files.
# Waiting OpenMP threads sleep: ctest -j2 runs two tests on the 2 cores (tests/dem/CMakeLists.txt).
flowlayer_add_gtest(NAME test_tools DISCOVERY_TIMEOUT 30 ENVIRONMENT "OMP_WAIT_POLICY=passive"
  SOURCES
    test_cli.cpp
    test_setup_file.cpp
    test_campaign_cli.cpp
    test_provenance_cli.cpp
    test_series_cli.cpp
    test_frame_fields_cli.cpp
    test_option_values.cpp
    test_crash_resume.cpp
  LIBS flowlayer_sim flowlayer_io ${HDF5_C_LIBRARIES})
target_include_directories(test_tools PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_tools PRIVATE H5_USE_110_API
  FLOWLAYER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FLOWLAYER_EXE="$<TARGET_FILE:flowlayer>"
  FLOWLAYER_TEST_VERSION="${PROJECT_VERSION}"
  FLOWLAYER_TEST_NATIVE=$<BOOL:${FLOWLAYER_NATIVE}>
  FLOWLAYER_TEST_COMPILER_ID="${CMAKE_CXX_COMPILER_ID}"
  FLOWLAYER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_tools flowlayer)

# kill -9 at hundreds of points (every crash point of the writers, twice, and 300 random times;
# minutes), opt-in; the fast set CrashResume.* runs with the others (doc/reliability.md).
if(FLOWLAYER_LONG_TESTS)
  add_test(NAME tools.crash_resume_hundreds
    COMMAND test_tools --gtest_also_run_disabled_tests --gtest_filter=CrashResume.DISABLED_*)
  set_tests_properties(tools.crash_resume_hundreds PROPERTIES LABELS long TIMEOUT 3600
    ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()

# The README's main job, short: every output present and well formed (needs gnuplot).
add_test(NAME tools.main_job_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/main_job_smoke.sh $<TARGET_FILE:flowlayer> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.main_job_smoke PROPERTIES TIMEOUT 300)

# scripts/drum-campaign.sh, tiny: beds reused, repetitions summarised, reruns skip finished files.
add_test(NAME tools.drum_campaign_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/drum_campaign_smoke.sh $<TARGET_FILE:flowlayer> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.drum_campaign_smoke PROPERTIES TIMEOUT 300)

# `campaign slurm` on a single-node Slurm of the test's own (munged, slurmctld, slurmd in a temporary
# directory): sbatch, requeue before the time limit, resubmission after scancel. Skipped (exit 77)
# where slurm-wlm or munge is not installed, or not as root.
add_test(NAME tools.slurm_campaign
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign.sh $<TARGET_FILE:flowlayer> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.slurm_campaign PROPERTIES TIMEOUT 240 LABELS slurm SKIP_RETURN_CODE 77)

# cmake --install into a fresh prefix; the installed program from another directory.
add_test(NAME tools.install_smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_smoke.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION} ${CMAKE_COMMAND})
set_tests_properties(tools.install_smoke PROPERTIES TIMEOUT 120)

# The build information: "unknown" outside a git work tree, the work tree's commit inside it,
# valid C++ whatever the flags hold.
add_test(NAME tools.build_info
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_info.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} ${CMAKE_COMMAND})
set_tests_properties(tools.build_info PROPERTIES TIMEOUT 60)

# Every CSV column a verb writes has its unit in that verb's --help (a two-run campaign included).
add_test(NAME tools.csv_units
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/csv_units.py $<TARGET_FILE:flowlayer> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.csv_units PROPERTIES TIMEOUT 120 ENVIRONMENT "OMP_WAIT_POLICY=passive")
