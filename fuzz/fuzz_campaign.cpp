// Fuzz harness: bytes as a campaign TOML file through sim::read_campaign. The only acceptable
// refusal is fl::InputError.
#include "analysis/io/error.hpp"
#include "fuzz_input.hpp"
#include "sim/campaign/campaign_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)fl::sim::read_campaign(fl::fuzz::as_text(data, size), "fuzz.toml");
  } catch (const fl::InputError&) {
  }
  return 0;
}
