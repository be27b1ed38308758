# Google Benchmark programs (run by hand; never part of ctest timing).

# Algorithm 1 benchmark: the full sweep (55 intervals x 5 bin widths) per synthetic frame.
add_executable(bench_layer bench_layer.cpp)
target_link_libraries(bench_layer PRIVATE flowlayer_analysis benchmark::benchmark flowlayer_warnings)

# DEM benchmarks.
#  bench_drum_side: the side-by-side drum benchmark against LIGGGHTS (bench/liggghts/side_by_side.sh).
#  bench_dem:       Google Benchmark kernels (contact law per pair, neighbour build, one full step).
add_executable(bench_drum_side drum_side.cpp)
target_link_libraries(bench_drum_side PRIVATE flowlayer_dem flowlayer_io flowlayer_warnings)
add_executable(bench_runfile_write runfile_write.cpp)
target_link_libraries(bench_runfile_write PRIVATE flowlayer_io flowlayer_warnings)
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE flowlayer_dem benchmark::benchmark flowlayer_warnings)

if(FLOWLAYER_BUILD_TESTS)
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
