// Fuzz harness: bytes as a EDEM CSV export, read frame by frame through the public reader.
// Every frame returned must be valid; the only acceptable refusal is fl::InputError (anything
// else escapes and libFuzzer reports it).
#include "analysis/io/edem.hpp"
#include "analysis/io/error.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fl::fuzz::as_file(data, size, ".csv");
  fl::io::ReadOptions options;
  options.density = 2500.0;  // so that exports without a mass column are read too
  try {
    auto reader = fl::io::open_edem_csv(path, options);
    fl::analysis::Frame frame;
    while (reader->next(frame)) frame.validate("fuzz");
  } catch (const fl::InputError&) {
  }
  return 0;
}
