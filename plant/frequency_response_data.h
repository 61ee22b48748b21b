// Frequency-response data (FRD): the one type for measured or computed responses,
// used by identification, design (FIR inverse), verification (checks on raw ETFE) and
// reports. Frequencies in Hz, complex values, per-point noise variance of the value
// (0 when unknown or exact).
//   FrequencyResponseData g = Etfe(...);          // plant/etfe.h
//   for (size_t k = 0; k < g.size(); ++k) use(g.freq_hz[k], g.value[k]);
#pragma once

#include <complex>
#include <vector>

#include "core/transfer_function.h"

namespace rcbench {

struct FrequencyResponseData {
  double sample_period_s = 1e-4;
  int period_samples = 0;       // M of the DFT grid the bins come from (0 if not a grid)
  std::vector<int> bin;         // DFT bin index k of each point (f = k / (M Ts)), if a grid
  std::vector<double> freq_hz;  // ascending
  std::vector<std::complex<double>> value;
  std::vector<double> variance;  // E|G_hat - G|^2 of each point, >= 0
  std::size_t size() const { return freq_hz.size(); }
};

// Samples a transfer function on the N-bin grid k = 0..N/2 (variance 0).
FrequencyResponseData SampleOnGrid(const TransferFunction& g, int period_samples);

}  // namespace rcbench
