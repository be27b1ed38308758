// Fuzz harness: bytes as a setup TOML file through sim::read_setup (kind named in the text).
// The only acceptable refusal is fl::InputError.
#include "analysis/io/error.hpp"
#include "fuzz_input.hpp"
#include "sim/setup_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)fl::sim::read_setup(fl::fuzz::as_text(data, size), "fuzz.toml");
  } catch (const fl::InputError&) {
  }
  return 0;
}
