#include "relax/relax.h"

#include <chrono>
#include <cmath>
#include <gtest/gtest.h>

#include "relax/synthetic.h"

namespace lm::relax {
namespace {

double max_node_distance(const RelaxResult& a, const RelaxResult& b) {
  double d = 0;
  for (std::size_t n = 0; n < a.u.size(); ++n)
    d = std::max(d, std::hypot((a.u[n] - b.u[n]) * a.width, (a.v[n] - b.v[n]) * a.height));
  return d;
}

TEST(Relax, Smoke) {
  for (int size : {64}) {
    for (bool charts : {false, true}) {
      const Gradient g = synthetic::shadow_edges(size, size, charts);
      RelaxOptions o;
      o.epsilon = 1e-2;
      o.dynamic = true;
      o.tolerance = 1e-5;
      o.schedule = Schedule::Plain;
      auto t0 = std::chrono::steady_clock::now();
      const RelaxResult p = relax(g, o);
      auto t1 = std::chrono::steady_clock::now();
      o.schedule = Schedule::Multires;
      const RelaxResult m = relax(g, o);
      auto t2 = std::chrono::steady_clock::now();
      validate(p, o.boundary, "p");
      validate(m, o.boundary, "m");
      printf("%d charts %d plain steps %d (%.2fs) res %g move %g | multires steps %d (%.2fs) levels:", size, charts, p.steps,
             std::chrono::duration<double>(t1 - t0).count(), p.residual, p.move, m.steps,
             std::chrono::duration<double>(t2 - t1).count());
      for (int s : m.level_steps) printf(" %d", s);
      printf(" | dist %g | scale %g %g\n", max_node_distance(p, m), p.min_scale, p.max_scale);
    }
  }
}

}  // namespace
}  // namespace lm::relax
