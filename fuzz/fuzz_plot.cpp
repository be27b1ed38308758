// Fuzz harness: the CSV readers of the `plot` verbs. The first byte chooses the verb (layer,
// quiver, surface, heap, by its value mod 4), the rest is its CSV input; the verb's script is
// built from it (kpi::*_script reads and checks the CSV, gnuplot is not run). The only acceptable
// refusal is fl::InputError.
#include "analysis/io/error.hpp"
#include "analysis/kpi/plot.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto path = fl::fuzz::as_file(data + 1, size - 1, ".csv");
  try {
    switch (data[0] % 4) {
      case 0:
        (void)fl::kpi::layer_script(path);
        break;
      case 1:
        (void)fl::kpi::quiver_script(path);
        break;
      case 2:
        (void)fl::kpi::surface_script(path);
        break;
      default:
        (void)fl::kpi::heap_script(path);
        break;
    }
  } catch (const fl::InputError&) {
  }
  return 0;
}
