# Fuzz harnesses (libFuzzer): one per reader, built with FLOWLAYER_FUZZ=ON and clang.
# Commands, executions and findings: doc/reliability.md.
function(flowlayer_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN} flowlayer_warnings)
endfunction()

flowlayer_fuzzer(fuzz_liggghts flowlayer_io)
flowlayer_fuzzer(fuzz_edem flowlayer_io)
flowlayer_fuzzer(fuzz_setup flowlayer_setup)
flowlayer_fuzzer(fuzz_campaign flowlayer_campaign)
flowlayer_fuzzer(fuzz_measured flowlayer_kpi)
flowlayer_fuzzer(fuzz_dump_gz flowlayer_io ZLIB::ZLIB)
flowlayer_fuzzer(fuzz_runfile flowlayer_io)
flowlayer_fuzzer(fuzz_checkpoint flowlayer_sim)
flowlayer_fuzzer(fuzz_plot flowlayer_kpi)
