// Wall time and steps of `relax` on synthetic shadow-edge gradients
// (four charts, 2-texel gutters, a band of empty space), 256² … 2048², for
// the plain and the multi-resolution schedule. Plain runs are capped at a
// step budget (they need O(N²) steps: hours at 2048²); their counters say
// whether they converged, and time / steps gives their cost per step.
#include <benchmark/benchmark.h>

#include "relax/relax.h"
#include "relax/synthetic.h"

namespace {

void run(benchmark::State& state, lm::relax::Schedule schedule) {
  const int size = int(state.range(0));
  const lm::relax::Gradient g = lm::relax::synthetic::shadow_edges(size, size, /*charts=*/true);
  lm::relax::RelaxOptions o;
  o.schedule = schedule;
  o.dynamic = true;
  if (schedule == lm::relax::Schedule::Plain) o.max_steps = int(state.range(1));
  lm::relax::RelaxResult r;
  for (auto _ : state) {
    r = lm::relax::relax(g, o);
    benchmark::DoNotOptimize(r.u.data());
  }
  state.counters["steps"] = r.steps;
  state.counters["fine_steps"] = r.level_steps.back();
  state.counters["converged"] = r.converged;
  state.counters["residual"] = r.residual;
  state.counters["move"] = r.move;
  state.counters["max_scale"] = r.max_scale;
}

void BM_RelaxMultires(benchmark::State& state) { run(state, lm::relax::Schedule::Multires); }
void BM_RelaxPlain(benchmark::State& state) { run(state, lm::relax::Schedule::Plain); }

}  // namespace

BENCHMARK(BM_RelaxMultires)->Arg(256)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_RelaxPlain)
    ->Args({256, 2000})
    ->Args({512, 500})
    ->Args({1024, 100})
    ->Args({2048, 20})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_MAIN();
