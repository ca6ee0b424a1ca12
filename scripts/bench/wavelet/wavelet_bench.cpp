// Google Benchmark of lm::wavelet on a 4096² float image: one-level dwt2 per
// filter (compare with pywt.dwt2 in run.py) and the full gradient, at 1 and 2
// threads. Run through run.py, which writes the image and times PyWavelets.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "bench_image.h"
#include "wavelet/dwt2.h"
#include "wavelet/gradient.h"

namespace lm::wavelet {
namespace {

const Plane<float>& image() {
  static const Plane<float> plane = bench::bench_plane();
  return plane;
}

const Image& lightmap() {
  static const Image map = bench::bench_lightmap(image());
  return map;
}

void BM_Dwt2(benchmark::State& state) {
  const Filter filter = all_filters()[std::size_t(state.range(0))];
  const Mode mode = state.range(1) ? Mode::Symmetric : Mode::Periodization;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(2)));
  state.SetLabel(filter_name(filter) + "/" + mode_name(mode) + "/threads:" + std::to_string(state.range(2)));
  for (auto _ : state) {
    state.PauseTiming();
    Plane<float> copy = image();  // the copy is the caller's; the transform then works in it
    state.ResumeTiming();
    Plane<float> packed = dwt2_packed(std::move(copy), filter, mode);
    benchmark::DoNotOptimize(packed.texels.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(image().texels.size() * sizeof(float)));
}

void BM_Gradient(benchmark::State& state) {
  GradientOptions options;
  options.filter = all_filters()[std::size_t(state.range(0))];
  options.relative = true;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  state.SetLabel(filter_name(options.filter) + "/threads:" + std::to_string(state.range(1)));
  for (auto _ : state) {
    Gradient g = gradient(lightmap(), options);
    benchmark::DoNotOptimize(g.image.channels.data());
  }
}

void dwt2_arguments(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int mode : {0, 1})
      for (int f = 0; f < int(all_filters().size()); ++f) b->Args({f, mode, threads});
}

void gradient_arguments(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int f = 0; f < int(all_filters().size()); ++f) b->Args({f, threads});
}

BENCHMARK(BM_Dwt2)->Apply(dwt2_arguments)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_Gradient)->Apply(gradient_arguments)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

}  // namespace
}  // namespace lm::wavelet

BENCHMARK_MAIN();
