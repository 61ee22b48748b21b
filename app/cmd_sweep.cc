// rcbench sweep [--variant V ...] [--shard i/n] [--threads T] [--periods P] --out rows.csv
// rcbench sweep --merge a.csv b.csv ... [--expect N] --out merged.csv
// rcbench sweep --mismatch [--variant V ...] [--periods P] --out mismatch.csv
// rcbench sweep --design d.json [--design e.json ...] --plant model.json|<preset>
//               [--reference R] [--shard i/n] [--threads T] [--periods P] --out rows.csv
// Robustness sweeps over the stage's resonance, damping, gain, extra delay and noise
// (docs/verification.md); shards run index % n == i, --merge joins and summarises.
// --design sweeps the given designs around the plant model's first resonance (PerturbModel,
// verify/sweep.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "core/format.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/presets.h"
#include "variants/controller.h"
#include "variants/design_file.h"
#include "verify/loop.h"
#include "verify/sweep.h"

namespace rcbench::cli {
namespace {

void PrintSummary(const std::vector<SweepRow>& rows) {
  for (const SweepSummary& s : SummariseSweep(rows)) {
    std::printf("%-18s stable %d/%d, worst e_rms %.4g %%, robust freq x{", s.variant.c_str(),
                s.stable_points, s.points, s.worst_e_rms_pct);
    for (double v : s.robust_freq_scales) std::printf(" %g", v);
    std::printf(" } gain x{");
    for (double v : s.robust_gain_scales) std::printf(" %g", v);
    std::printf(" } delay +{");
    for (int v : s.robust_extra_delays) std::printf(" %d", v);
    std::printf(" }\n");
  }
}

// The line of a file's first "key" (1-based), 0 if absent: the field an error names.
int LineOf(const std::string& text, const std::string& key) {
  const size_t at = text.find("\"" + key + "\"");
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// --plant: a stage preset's exact linear model, or a model.json.
TransferFunction ReadPlant(const std::string& plant) {
  for (const std::string& name : PlantPresetNames())
    if (plant == name) return PlantModelFromSpec(GetPlantPreset(name).spec).tf;
  return ReadModelFile(plant);
}

// The designs and the plant of a --design sweep, each design at the plant's rate and every
// variant once (errors name the files).
ModelSweep ReadModelSweep(const std::vector<std::string>& design_files, const std::string& plant) {
  ModelSweep m;
  m.plant = ReadPlant(plant);
  const double ts = m.plant.sample_period_s;
  // The model is simulated as a sampled plant, whose output cannot depend on the same
  // sample's input, and perturbed at its first resonance.
  if (m.plant.RelativeDelay() < 1)
    throw InputError(plant, 0, "delay",
                     "the model has feedthrough (delay 0 and num[0] != 0): a sampled plant "
                     "responds one sample late at the earliest (fit with --delay 1 or more)");
  try {
    const ModelResonance r = FirstResonance(m.plant);
    std::printf("plant %s: first resonance %.6g Hz, zeta %.4g (perturbed by the sweep)\n",
                plant.c_str(), r.freq_hz, r.zeta);
  } catch (const std::invalid_argument& e) {
    throw InputError(plant, 0, "den", e.what());
  }
  std::vector<std::string> from;
  for (const std::string& f : design_files) {
    const std::string text = ReadFile(f);
    ControllerDesign d = ParseDesignJson(text, f);
    if (!(std::abs(d.sample_period_s - ts) <=
          kSamplePeriodRelTol * std::max(d.sample_period_s, ts)))
      throw InputError(f, LineOf(text, "sample_period_s"), "sample_period_s",
                       "is " + FormatForMessage(d.sample_period_s) + " s, but the plant " + plant +
                           " runs at sample_period_s = " + FormatForMessage(ts) +
                           " s: a design is swept on a plant of its own rate");
    for (size_t i = 0; i < m.designs.size(); ++i)
      if (m.designs[i].variant == d.variant)
        throw InputError(f, LineOf(text, "variant"), "variant",
                         d.variant + " is also the design in " + from[i] +
                             " (each variant's points run once: one design per variant)");
    from.push_back(f);
    m.designs.push_back(std::move(d));
  }
  return m;
}

}  // namespace

void RegisterSweep(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("sweep", "Robustness sweeps (sharded, mergeable) and period mismatch");
  struct Args {
    std::vector<std::string> variants, merge, designs;
    std::string shard = "0/1", out, plant, reference;
    int threads = 0, periods = 30;
    long expect = 0;
    bool mismatch = false;
  };
  auto a = std::make_shared<Args>();
  auto* variant = cmd->add_option("--variant", a->variants, "variants, each once (default: all)");
  auto* shard = cmd->add_option("--shard", a->shard, "i/n: run the points with index % n == i")
                    ->capture_default_str();
  auto* threads =
      cmd->add_option("--threads", a->threads,
                      "worker threads, 0.." + std::to_string(kMaxSweepThreads) + " (0 = all cores)")
          ->check(CLI::Range(0, kMaxSweepThreads));
  auto* periods =
      cmd->add_option("--periods", a->periods,
                      "simulated periods per point, " + std::to_string(kMinSweepPeriods) + ".." +
                          std::to_string(kMaxSweepPeriods) +
                          " (--mismatch: " + std::to_string(kMinMismatchPeriods) + ".." +
                          std::to_string(kMaxSweepPeriods) + ")")
          ->check(CLI::Range(kMinSweepPeriods, kMaxSweepPeriods));
  auto* merge = cmd->add_option("--merge", a->merge,
                                "shard CSVs to merge (the run is read from their metadata)");
  auto* expect = cmd->add_option("--expect", a->expect,
                                 "with --merge: the total number of points, checked against the "
                                 "shards' metadata (0 = do not check)");
  auto* mismatch =
      cmd->add_flag("--mismatch", a->mismatch, "reference-period mismatch study instead");
  auto* design = cmd->add_option(
      "--design", a->designs, "design.json to sweep around --plant (repeatable, one per variant)");
  auto* plant = cmd->add_option("--plant", a->plant,
                                "with --design: model.json (e.g. rcbench fit) or a stage preset");
  auto* reference =
      cmd->add_option("--reference", a->reference,
                      "with --design: tracked reference (default: 1 um triangle at 1/(N Ts))");
  AddOutOption(cmd, a->out, "CSV to write (atomically)");
  design->needs(plant)->excludes(variant)->excludes(merge)->excludes(mismatch);
  plant->needs(design);
  reference->needs(design);
  // Options a mode would ignore are refused: --merge takes its run from the shards,
  // --mismatch runs every delta of its variants on one thread.
  merge->excludes(shard)->excludes(variant)->excludes(periods)->excludes(threads);
  mismatch->excludes(merge)->excludes(shard)->excludes(threads)->excludes(expect);
  expect->needs(merge);
  cmd->callback([a] {
    if (!a->out.empty()) {
      std::vector<NamedInput> inputs;
      for (const std::string& f : a->merge) inputs.push_back({"--merge", f});
      for (const std::string& f : a->designs) inputs.push_back({"--design", f});
      if (!a->plant.empty()) inputs.push_back({"--plant", a->plant});
      CheckOutputFile("--out", a->out, inputs);
    }
    CheckVariantList(a->variants);
    if (a->mismatch) {
      if (a->periods < kMinMismatchPeriods)
        throw std::invalid_argument(
            "--periods " + std::to_string(a->periods) + ": --mismatch needs " +
            std::to_string(kMinMismatchPeriods) + ".." + std::to_string(kMaxSweepPeriods) +
            " (a half-sample mismatch leaves one complete period fewer than run)");
      const std::vector<std::string> vs = a->variants.empty() ? VariantNames() : a->variants;
      std::string csv = "variant,delta_samples,e_rms_pct\n";
      for (const MismatchRow& r : RunPeriodMismatch(vs, {-2, -1, -0.5, 0, 0.5, 1, 2}, a->periods)) {
        std::printf("%-18s delta %+5.1f samples  e_rms %.5g %%\n", r.variant.c_str(),
                    r.delta_samples, r.e_rms_pct);
        csv += r.variant + "," + FormatSignificant(r.delta_samples, kRoundTripDigits) + "," +
               FormatSignificant(r.e_rms_pct, kRoundTripDigits) + "\n";
      }
      if (!a->out.empty()) WriteFileAtomic(a->out, csv);
      return;
    }
    std::vector<SweepRow> rows;
    SweepMeta meta;
    if (!a->merge.empty()) {
      std::vector<SweepShardFile> shards;
      for (const std::string& f : a->merge) shards.push_back(SweepRowsFromCsv(ReadFile(f), f));
      rows = MergeSweepShards(shards, a->expect);
      meta = shards.front().meta;
      meta.shard = {0, 1};  // the merged file is the whole sweep, itself mergeable
      std::string designs;
      for (const std::string& d : meta.designs) designs += (designs.empty() ? "" : ", ") + d;
      std::printf("plant %s, designs %s (from the shards)\n",
                  meta.plant.empty() ? kPresetSweepText : meta.plant.c_str(),
                  meta.designs.empty() ? kPresetSweepText : designs.c_str());
    } else if (!a->designs.empty()) {
      ModelSweep m = ReadModelSweep(a->designs, a->plant);
      m.axes = DefaultSweep();
      m.axes.periods = a->periods;
      m.reference = a->reference;
      const Shard shard = ParseShard(a->shard);
      meta = MetaOf(ModelSweepAxes(m), shard);
      meta.plant = a->plant;  // recorded in the CSV, so that a merge names them too
      meta.designs = a->designs;
      rows = RunModelSweep(m, shard, a->threads);
    } else {
      SweepSpec s = DefaultSweep();
      if (!a->variants.empty()) s.variants = a->variants;
      s.periods = a->periods;
      const Shard shard = ParseShard(a->shard);
      meta = MetaOf(s, shard);
      rows = RunSweep(s, shard, a->threads);
    }
    PrintSummary(rows);
    if (!a->out.empty()) {
      WriteFileAtomic(a->out, SweepRowsToCsv(meta, rows));
      std::printf("wrote %s (%zu points)\n", a->out.c_str(), rows.size());
    }
  });
}

}  // namespace rcbench::cli
