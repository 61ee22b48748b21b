// Internal to reports/: the user's plant as the measured-data pipeline takes it
// (reports/stage_measured*.cc), whatever file it came from.
//   MeasuredInput in = LoadMeasuredInput(config);   // throws InputError (exit 2)
//   StageMeasuredData(ctx);                          // the whole comparison on it
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "plant/frequency_response_data.h"
#include "plant/uy_file.h"
#include "reports/config.h"

namespace rcbench {

struct MeasuredInput {
  std::string source;       // the file the response comes from (or the model's), for the text
  std::string description;  // "u,y data (16 periods)", "ETFE", "model"
  // The response on the N-bin grid with its variance: the ETFE of the u,y data, the ETFE
  // file, or (model only) the model sampled on the grid (variance 0).
  FrequencyResponseData response;
  bool response_measured = false;         // false: sampled from the model
  std::optional<TransferFunction> model;  // --model: used instead of a fit
  std::vector<double> u, y;               // --data: the time records (whole periods)
  double sample_rate_hz = 0.0;
  int period_samples = 0;
  // Output noise level (output units): estimated from the spread of the periods of u,y data
  // (MeasuredNoiseStd); 0 when the inputs do not give it.
  double noise_std = 0.0;
  std::string noise_method;  // how noise_std was obtained, for the text
};

// Reads the configuration's --data / --etfe / --model, takes the rate and N from the files'
// metadata (sample_rate_hz or sample_period_s, period_samples; model.json's sample_period_s)
// and checks the flags against them. Throws InputError naming the file, line and field for
// a disagreement, a missing rate or N, fewer than kMinMeasuredPeriods whole periods, or a
// non-finite sample; nothing is written before it returns.
MeasuredInput LoadMeasuredInput(const ReportConfig& config);

// Whole periods the u,y data must hold after --discard: the ETFE averages them, and the
// noise estimate compares them with their mean (one period gives no spread); as identify's.
inline constexpr int kMinMeasuredPeriods = kMinUyPeriods;

// The output noise standard deviation of P >= 2 whole periods of a periodic experiment in
// steady state: the residual of each period about the period mean, sum r^2 / (N (P - 1)),
// unbiased for white noise. Throws std::invalid_argument for fewer than 2 periods.
double MeasuredNoiseStd(const std::vector<double>& y, int period_samples);

// The loops' Bode grid (report --data's loop figures and their peak ids): points per
// harmonic spacing fs/N, from fs/(4N) to Nyquist. An RC loop's comb is N-periodic: 4
// holds each harmonic (where |S| has its notches) and each midpoint (z^-N = -1, where the
// comb peaks) with the quarter points between; for N = 840 it is 1680 frequencies.
inline constexpr int kLoopGridPointsPerBin = 4;

// The default references of the predicted tracking: a sine and a triangle of 1 um at fs/N.
std::vector<std::string> DefaultMeasuredReferences(double sample_rate_hz, int period_samples);

}  // namespace rcbench
