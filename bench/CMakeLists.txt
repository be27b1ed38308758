# Google Benchmark programs (run by hand; never part of ctest timing).

# Algorithm 1 benchmark: the full sweep (55 intervals x 5 bin widths) per synthetic frame.
add_executable(bench_layer bench_layer.cpp)
target_link_libraries(bench_layer PRIVATE flowlayer_analysis benchmark::benchmark flowlayer_warnings)

# The sweep against numpy (bench/numpy/sweep_vs_numpy.sh): a synthetic drum frame as a LIGGGHTS dump.
add_executable(bench_make_dump numpy/make_dump.cpp)
target_link_libraries(bench_make_dump PRIVATE flowlayer_analysis flowlayer_io flowlayer_warnings)

# DEM benchmarks.
#  bench_drum_side: the side-by-side drum benchmark against LIGGGHTS (bench/liggghts/side_by_side.sh).
#  bench_dem:       Google Benchmark kernels (contact law per pair, neighbour build, one full step).
add_executable(bench_drum_side drum_side.cpp)
target_link_libraries(bench_drum_side PRIVATE flowlayer_dem flowlayer_io flowlayer_warnings)
add_executable(bench_runfile_write runfile_write.cpp)
target_link_libraries(bench_runfile_write PRIVATE flowlayer_io flowlayer_warnings)
add_executable(bench_memory memory_scale.cpp)
target_link_libraries(bench_memory PRIVATE flowlayer_dem flowlayer_warnings)
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE flowlayer_dem benchmark::benchmark flowlayer_warnings)

if(FLOWLAYER_BUILD_TESTS)
  # The numpy program of the sweep benchmark computes what `flowlayer sweep` does (skipped without numpy).
  if(Python3_EXECUTABLE)
    set(_py ${Python3_EXECUTABLE})
  else()
    set(_py python3)
  endif()
  add_test(NAME bench.SweepAgreesWithNumpy
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/numpy/check_sweep.py $<TARGET_FILE:flowlayer>
                   $<TARGET_FILE:bench_make_dump> ${CMAKE_CURRENT_BINARY_DIR}/sweep_numpy_check)
  set_tests_properties(bench.SweepAgreesWithNumpy PROPERTIES LABELS numpy SKIP_RETURN_CODE 77 TIMEOUT 120)
  # Bad input to the dump generator and the timing script: the value named, a non-zero exit.
  add_test(NAME bench.MakeDumpNamesACountThatIsNotANumber COMMAND bench_make_dump --particles 12x --out unused.dump)
  set_tests_properties(bench.MakeDumpNamesACountThatIsNotANumber PROPERTIES PASS_REGULAR_EXPRESSION
                                                                            "--particles '12x': not a whole number")
  add_test(NAME bench.MakeDumpExitsNonZeroOnAnUnknownOption COMMAND bench_make_dump --size 3 --out unused.dump)
  set_tests_properties(bench.MakeDumpExitsNonZeroOnAnUnknownOption PROPERTIES WILL_FAIL TRUE)
  add_test(NAME bench.SweepVsNumpyNamesBadRounds COMMAND env ROUNDS=2x bash
                                                         ${CMAKE_CURRENT_SOURCE_DIR}/numpy/sweep_vs_numpy.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(bench.SweepVsNumpyNamesBadRounds PROPERTIES PASS_REGULAR_EXPRESSION "ROUNDS='2x': must be a whole")
  # Bad input to the benchmark: an option value that is not a number is named, and the exit is non-zero.
  add_test(NAME bench.DrumSideNamesAnOptionThatIsNotANumber COMMAND bench_drum_side params --shear-modulus 3.3e7x)
  set_tests_properties(bench.DrumSideNamesAnOptionThatIsNotANumber PROPERTIES PASS_REGULAR_EXPRESSION
                                                                              "--shear-modulus '3.3e7x': not a number")
  add_test(NAME bench.DrumSideExitsNonZeroOnAnOptionThatIsNotANumber COMMAND bench_drum_side params --shear-modulus abc)
  set_tests_properties(bench.DrumSideExitsNonZeroOnAnOptionThatIsNotANumber PROPERTIES WILL_FAIL TRUE)
  add_test(NAME bench.DrumSideTakesAPlainNumber COMMAND bench_drum_side params --shear-modulus 3.3e7)
  # The side-by-side script refuses a bad CEILING / REPS before it runs anything (exit 2, the value named).
  set(_sbs ${CMAKE_CURRENT_SOURCE_DIR}/liggghts/side_by_side.sh)
  add_test(NAME bench.SideBySideNamesABadCeiling COMMAND env CEILING=yes bash ${_sbs} ${CMAKE_BINARY_DIR})
  set_tests_properties(bench.SideBySideNamesABadCeiling PROPERTIES PASS_REGULAR_EXPRESSION "CEILING='yes': must be 0 or 1")
  add_test(NAME bench.SideBySideNamesBadRounds COMMAND env REPS=2x bash ${_sbs} ${CMAKE_BINARY_DIR})
  set_tests_properties(bench.SideBySideNamesBadRounds PROPERTIES PASS_REGULAR_EXPRESSION "REPS='2x': must be a whole")
  add_test(NAME bench.SideBySideExitsNonZeroOnABadCeiling COMMAND env CEILING=2 bash ${_sbs} ${CMAKE_BINARY_DIR})
  set_tests_properties(bench.SideBySideExitsNonZeroOnABadCeiling PROPERTIES WILL_FAIL TRUE)
endif()
