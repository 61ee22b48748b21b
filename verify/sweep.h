// Robustness sweeps: each variant's preset design against perturbed stages (resonance
// frequency, damping, gain, extra delay, sensor noise), or given designs around a given plant
// model (RunModelSweep) - exact stability by the argument principle and the tracking error
// by simulation. Points are numbered; `--shard i/n`
// runs the points with index % n == i, and MergeSweepShards joins shard outputs (checking
// that they come from one run and every point is present exactly once), so any batch
// scheduler can spread a sweep.
//   SweepSpec s = DefaultSweep();
//   std::vector<SweepRow> rows = RunSweep(s, {.index = 0, .count = 1}, 0);
#pragma once

#include <string>
#include <vector>

#include "core/transfer_function.h"
#include "variants/controller.h"

namespace rcbench {

struct SweepSpec {
  std::vector<std::string> variants;                         // default: all five
  std::vector<double> freq_scales{0.8, 0.9, 1.0, 1.1, 1.2};  // first mode's frequency x
  std::vector<double> zeta_scales{0.5, 1.0, 2.0};            // first mode's damping x
  std::vector<double> gain_scales{0.7, 1.0, 1.3};            // every mode's gain x
  std::vector<int> extra_delays{0, 1, 2, 3};                 // samples added to the plant
  std::vector<double> noise_std_um{0.0};                     // sensor noise
  int periods = 30;                                          // simulated periods per point
};
SweepSpec DefaultSweep();

struct SweepPoint {
  long index = 0;
  std::string variant;
  double freq_scale = 1, zeta_scale = 1, gain_scale = 1;
  int extra_delay = 0;
  double noise_std_um = 0;
};
std::vector<SweepPoint> EnumerateSweep(const SweepSpec& s);

struct Shard {
  int index = 0;  // [0, count)
  int count = 1;  // >= 1
};
// "i/n" with 0 <= i < n, decimal digits only (no spaces or signs); throws
// std::invalid_argument.
Shard ParseShard(const std::string& text);

// Throws std::invalid_argument if a variant is listed twice (its points would run twice).
void CheckVariantList(const std::vector<std::string>& variants);

struct SweepRow {
  SweepPoint point;
  bool stable = false;
  int unstable_poles = 0;
  double e_rms_pct = 0, e_max_pct = 0;  // +inf if unstable (not simulated)
};

// Upper limit of RunSweep's threads: a point takes milliseconds to seconds, so more workers
// than any host's cores only add stacks (8 MiB each by default); 256 covers the largest
// machines a shard runs on while keeping a typo like 100000 from exhausting the process.
inline constexpr int kMaxSweepThreads = 256;

// threads = 0: std::thread::hardware_concurrency() (at most kMaxSweepThreads); throws
// std::invalid_argument outside [0, kMaxSweepThreads]. If the system refuses a thread, the
// sweep runs on the threads it got (on the calling thread if none).
std::vector<SweepRow> RunSweep(const SweepSpec& s, Shard shard, int threads);

// Sweeps of given designs around a given plant model (a fit, a preset's linear model):
// the axes of SweepSpec applied to the model's first resonance, its gain and its delay.
//
// How a rational model G(z) = z^-d num(z^-1) / den(z^-1) is perturbed (PerturbModel):
//  - The first resonance is the complex pole pair p, conj(p) of lowest natural frequency
//    among those with a resonant peak (zeta < 1/sqrt(2)), read through s = ln(p) / Ts.
//  - G is split as z^-k K(z), k = max(d - 1, 0), and K's partial-fraction term of that pair,
//    c/(z - p) + conj, is read as the zero-order hold of a continuous term
//    (b1 s + b0) / (s^2 + 2 zeta w s + w^2) (ZOH maps c_s/(s - l) to c_s (p - 1)/l /(z - p)).
//  - w and zeta are scaled; the term keeps its normalised shape: b0 / w^2 (its static gain)
//    and b1 / w stay. The new term replaces the old one; every other pole, and the rest of
//    the partial fractions, stay as they are.
//  - The gain scales the whole model and the extra delay adds to d.
// For a modal stage without a sensor filter (ModalSpec::filter_poles_hz empty) this is
// exactly the preset perturbation of RunSweep (modes[0]'s frequency and damping, every
// mode's gain, the delay). With a filter in series the preset's perturbation also moves the
// filter poles' residues, which a rational model cannot tell from the rest.
struct ModelResonance {
  Complex pole;  // Im > 0
  double freq_hz = 0, zeta = 0;
};
// Throws std::invalid_argument if the model has no complex pole pair with zeta < 1/sqrt(2).
ModelResonance FirstResonance(const TransferFunction& g);
// freq_scale and zeta_scale > 0, the scaled resonance below Nyquist and zeta < 1, gain_scale
// finite and nonzero, d + extra_delay >= 0; else std::invalid_argument naming the value.
// Scales of exactly 1 return the model's own num and den.
TransferFunction PerturbModel(const TransferFunction& g, double freq_scale, double zeta_scale,
                              double gain_scale, int extra_delay);

struct ModelSweep {
  SweepSpec axes;  // axes.variants: the designs' variants, in order (ModelSweepAxes)
  std::vector<ControllerDesign> designs;  // distinct variants, each at the plant's rate
  TransferFunction plant;  // strictly proper (relative delay >= 1): it is also simulated
  // Tracked reference (ParseReference); "" = a 1 um triangle of period N Ts of each design
  // (a design with N = 0, pid-notch, takes the longest N among the designs).
  std::string reference;
};
// axes with variants set to the designs' variants (what MetaOf and the shard CSV record).
SweepSpec ModelSweepAxes(const ModelSweep& m);
// Each point: the exact test of the design on PerturbModel(plant, point) and, if stable, the
// tracking error of a simulation on that model. Throws std::invalid_argument for a design
// whose sample period is not the plant's (naming both), repeated variants, a plant with no
// first resonance or with feedthrough; threads and shards as RunSweep.
std::vector<SweepRow> RunModelSweep(const ModelSweep& m, Shard shard, int threads);

// What a shard CSV records of its run, on its first line, so that --merge can refuse shards
// of different runs and check every row against the point its index names:
//   # rcbench-sweep periods=30 shard=0/2 points=900 variants=pid-notch;standard-rc;...
//     freq_scales=0.8;...;1.2 zeta_scales=... gain_scales=... extra_delays=0;...
//     noise_std_um=0 plant=(presets) designs=(presets)         (one line in the file)
// points counts the whole sweep (every shard). plant and designs name what was swept: a
// --design sweep's --plant text (a preset's name or a model file) and design files as given
// (a space, '%', ';' or '(' in them written as %20, %25, %3B, %28), or kPresetSweepText for
// the preset sweep (each variant's preset design on its own stage).
inline constexpr const char* kPresetSweepText = "(presets)";
struct SweepMeta {
  SweepSpec spec;  // variants filled in
  Shard shard;
  long points = 0;
  std::string plant;                 // "": the preset sweep's stages
  std::vector<std::string> designs;  // empty: the preset designs
};
SweepMeta MetaOf(const SweepSpec& s, Shard shard);

struct SweepShardFile {
  std::string file;
  SweepMeta meta;
  std::vector<SweepRow> rows;  // in file order
};

// Accepted simulated periods per point, [kMinSweepPeriods, kMaxSweepPeriods]: the metrics
// take the last 5 periods (MetricOptions::metric_periods); 10000 periods of the longest
// preset reference is about 10^7 samples a point, the most a sweep is meant to spend.
inline constexpr int kMinSweepPeriods = 5;
inline constexpr int kMaxSweepPeriods = 10000;

std::string SweepRowsToCsv(const SweepMeta& meta, const std::vector<SweepRow>& rows);
// Throws InputError naming file, line and field for anything SweepRowsToCsv would not have
// written: a missing or malformed metadata line, an unknown or repeated variant, an axis
// value that is not finite, a changed header, a row whose index is not an integer of this shard
// (index % n == i, below points) or whose variant and axis values are not that point's, a
// stable flag other than 0/1, an error that is neither -1 (not simulated or diverged) nor
// finite and >= 0, a repeated index, a shard that lacks some of its points.
SweepShardFile SweepRowsFromCsv(const std::string& text, const std::string& file);
// Joins shards into the whole sweep, sorted by index: every shard must come from the same
// run (the same spec, points and shard count) and each shard 0..n-1 must be present once.
// expected_points > 0 must equal the total; 0 does not check it; negative is refused.
// Throws InputError / std::invalid_argument.
std::vector<SweepRow> MergeSweepShards(const std::vector<SweepShardFile>& shards,
                                       long expected_points);

struct SweepSummary {
  std::string variant;
  int points = 0, stable_points = 0;
  double worst_e_rms_pct = 0;  // over the stable points
  // Stable region per axis: the values at which every other-axis combination is stable.
  std::vector<double> robust_freq_scales, robust_zeta_scales, robust_gain_scales;
  std::vector<int> robust_extra_delays;
};
std::vector<SweepSummary> SummariseSweep(const std::vector<SweepRow>& rows);

// Reference-period mismatch: the true period is N + delta samples. The metrics take
// lround(N + delta) samples as the period, so a half-sample delta (N + 0.5 rounds up, and
// the run is lround(P (N + 0.5)) samples) holds one complete period fewer than P: the
// mismatch study needs one period more than a sweep point's kMinSweepPeriods.
inline constexpr int kMinMismatchPeriods = kMinSweepPeriods + 1;
// Complete metric periods in a run of `periods` true periods of period_samples + delta.
int CompletePeriodsAtMismatch(double period_samples, double delta_samples, int periods);
struct MismatchRow {
  std::string variant;
  double delta_samples = 0;
  double e_rms_pct = 0;
};
// periods in [kMinMismatchPeriods, kMaxSweepPeriods] and enough complete periods at every
// delta, distinct variants; else std::invalid_argument.
std::vector<MismatchRow> RunPeriodMismatch(const std::vector<std::string>& variants,
                                           const std::vector<double>& deltas, int periods);
// The same study of one design on `preset` tracking `reference` (a ParseReference spec).
std::vector<MismatchRow> RunPeriodMismatchOf(const ControllerDesign& d, const std::string& preset,
                                             const std::string& reference,
                                             const std::vector<double>& deltas, int periods);

}  // namespace rcbench
