// Fuzz harness: bytes as a measured-data TOML file (datasets/measured schema) through
// kpi::load_measured, which takes a path. The only acceptable refusal is fl::InputError.
#include "analysis/io/error.hpp"
#include "analysis/kpi/measured.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fl::fuzz::as_file(data, size, ".toml");
  try {
    (void)fl::kpi::load_measured(path);
  } catch (const fl::InputError&) {
  }
  return 0;
}
