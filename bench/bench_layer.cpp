// Algorithm 1 per frame: the full sweep of 55 normalised-speed intervals x 5 bin widths (1..5
// mean diameters) on seeded synthetic frames of 1e4, 1e5 and 1e6 particles, one core.
// Run: bench_layer --benchmark_min_time=0.5
#include "analysis/layer.hpp"
#include "analysis/synthetic.hpp"

#include <benchmark/benchmark.h>

namespace fa = fl::analysis;
namespace syn = fl::analysis::synthetic;

namespace {

fa::Frame incline(std::size_t n) {
  syn::InclineParams p;
  p.n_layer = n * 4 / 5;
  p.n_bed = n - p.n_layer;
  p.length = 0.2 * static_cast<double>(n) / 25000.0;  // constant particle density along the slope
  p.fluctuation = 0.05;
  p.d_spread = 0.2;
  return syn::incline_layer(p, 1);
}

fa::Frame drum(std::size_t n) {
  syn::DrumParams p;
  p.n_bed = n * 4 / 5;
  p.n_layer = n - p.n_bed;
  p.width = 0.01 * static_cast<double>(n) / 25000.0;
  p.speed_spread = 0.9;
  return syn::drum_frame(p, 1);
}

template <fa::Frame (*Make)(std::size_t)>
void BM_FullSweep(benchmark::State& state) {
  const fa::Frame f = Make(static_cast<std::size_t>(state.range(0)));
  const auto ivs = fa::grid_intervals(10);
  fa::LayerAnalysis an;
  an.compute(f, ivs);  // warm the workspace
  for (auto _ : state) {
    const auto& r = an.compute(f, ivs);
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["intervals"] = static_cast<double>(ivs.size());
}

}  // namespace

BENCHMARK_TEMPLATE(BM_FullSweep, incline)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_FullSweep, drum)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
