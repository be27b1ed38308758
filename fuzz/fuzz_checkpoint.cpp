// Fuzz harness: bytes as a state file (checkpoint or particle bed) through sim::load_checkpoint,
// which reads the whole state file (io::read_state_file, its provenance included) and checks
// every field the driver restores. The only acceptable refusal is fl::InputError.
#include "analysis/io/error.hpp"
#include "fuzz_input.hpp"
#include "sim/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fl::fuzz::as_file(data, size, ".ckpt");
  try {
    (void)fl::sim::load_checkpoint(path);
  } catch (const fl::InputError&) {
  }
  return 0;
}
