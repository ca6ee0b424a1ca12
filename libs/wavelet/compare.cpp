#include "wavelet/compare.h"

#include <algorithm>

namespace lm::wavelet {
namespace {

// Per-texel energy (max of N, E, S, W) of chart texels; gutters get 0.
Texels<float> texel_energy(const Image& lightmap, const GradientOptions& options, std::size_t& chart_texels) {
  const Gradient g = gradient(lightmap, options);
  const Image& img = g.image;
  const Texels<float>& mask = img.channel("mask").texels;
  Texels<float> energy = filled_texels(img.texel_count(), 0.0f);
  chart_texels = 0;
  for (std::size_t i = 0; i < energy.size(); ++i) {
    if (mask[i] == 0.0f) continue;
    ++chart_texels;
    energy[i] = std::max({img.channels[0].texels[i], img.channels[1].texels[i], img.channels[2].texels[i],
                          img.channels[3].texels[i]});
  }
  return energy;
}

GradientStatistics statistics(const Texels<float>& energy, std::size_t chart_texels) {
  GradientStatistics s;
  s.chart_texels = chart_texels;
  double sum = 0.0;
  for (float e : energy) sum += e;
  s.mean = chart_texels ? sum / double(chart_texels) : 0.0;
  s.p99 = percentile_of_positive({&energy}, 99.0);
  return s;
}

std::size_t count_at_least(const Texels<float>& energy, double threshold) {
  if (threshold <= 0.0) return 0;
  return std::size_t(std::count_if(energy.begin(), energy.end(), [&](float e) { return e >= threshold; }));
}

}  // namespace

Comparison compare_gradients(const Image& a, const Image& b, GradientOptions options) {
  options.normalize = false;
  Comparison result;
  std::size_t chart_a = 0, chart_b = 0;
  const Texels<float> ea = texel_energy(a, options, chart_a);
  const Texels<float> eb = texel_energy(b, options, chart_b);
  result.a = statistics(ea, chart_a);
  result.b = statistics(eb, chart_b);
  result.threshold = kTransitionShare * result.a.p99;
  result.a.transition_texels = count_at_least(ea, result.threshold);
  result.b.transition_texels = count_at_least(eb, result.threshold);
  return result;
}

}  // namespace lm::wavelet
