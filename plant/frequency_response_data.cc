#include "plant/frequency_response_data.h"

#include <stdexcept>

namespace rcbench {

FrequencyResponseData SampleOnGrid(const TransferFunction& g, int n) {
  if (n < 2) throw std::invalid_argument("SampleOnGrid: period_samples must be >= 2");
  FrequencyResponseData d;
  d.sample_period_s = g.sample_period_s;
  d.period_samples = n;
  for (int k = 0; k <= n / 2; ++k) {
    const double f = k / (n * g.sample_period_s);
    d.bin.push_back(k);
    d.freq_hz.push_back(f);
    d.value.push_back(g.AtHz(f));
    d.variance.push_back(0.0);
  }
  return d;
}

}  // namespace rcbench
