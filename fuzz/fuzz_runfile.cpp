// Fuzz harness: bytes as a flowlayer HDF5 run file, read frame by frame through the public
// reader (header, /setup, provenance, every frame). Every frame returned must be valid; the only
// acceptable refusal is fl::InputError (anything else escapes and libFuzzer reports it).
#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fl::fuzz::as_file(data, size, ".h5");
  try {
    auto reader = fl::io::open_run_file(path);
    fl::analysis::Frame frame;
    while (reader->next(frame)) frame.validate("fuzz");
  } catch (const fl::InputError&) {
  }
  return 0;
}
