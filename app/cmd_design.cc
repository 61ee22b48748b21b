// rcbench design --variant V (--preset P | --model model.json | --etfe etfe.csv | --frf frf.csv)
//                [--period-samples N] [--fir-taps L] [--cutoff-hz F] [--window W [--kaiser-beta B]]
//                --out design.json
// Designs one controller and writes its design file (variants/design_file.h).
// etfe.csv (plant/etfe_file.h): columns freq_hz, re, im (optional var, bin); metadata
// "# sample_period_s = Ts" (or sample_rate_hz) and "# period_samples = M" (the DFT grid).
// --etfe gives every variant its sample rate, and N = M to a variant with period memory.
// frf.csv (plant/frf_file.h): a measured response at any spacing, interpolated onto the
// --period-samples N grid for fir-inverse-rc (the design's notes say so).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli_frf.h"
#include "app/commands.h"
#include "core/format.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "plant/etfe_file.h"
#include "plant/frequency_response_data.h"
#include "plant/frf_file.h"
#include "plant/presets.h"
#include "variants/design_file.h"
#include "variants/fir_design.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "verify/loop.h"

namespace rcbench::cli {
namespace {

struct DesignOptions {
  std::string variant, preset, model, etfe, out, window;
  int period_samples = 0, fir_taps = 0, memory_order = 0;
  double cutoff_hz = 0.0, kaiser_beta = 0.0;
  // Whether the flag was on the command line (an explicit 0 is refused, not a default).
  bool period_given = false, taps_given = false, cutoff_given = false, beta_given = false,
       order_given = false;
};

// Runs a design from the data in `file` (a model or an ETFE, already read): a design error
// (N <= d + s, a cut-off above the file's Nyquist, an inverse that overflows, ...) depends
// on that file, so it is reported as an InputError naming it.
// The design options given on the command line, as typed: " with --cutoff-hz 1e9", or "".
std::string GivenOptions(const DesignOptions& o) {
  std::string s;
  if (o.period_given) s += " --period-samples " + std::to_string(o.period_samples);
  if (o.taps_given) s += " --fir-taps " + std::to_string(o.fir_taps);
  if (o.cutoff_given) s += " --cutoff-hz " + FormatSignificant(o.cutoff_hz, 9);
  if (!o.window.empty()) s += " --window " + o.window;
  if (o.beta_given) s += " --kaiser-beta " + FormatSignificant(o.kaiser_beta, 9);
  if (o.order_given) s += " --memory-order " + std::to_string(o.memory_order);
  return s.empty() ? s : " with" + s;
}

template <class DesignFn>
ControllerDesign NamingInput(const std::string& file, const DesignOptions& o, DesignFn design) {
  try {
    return design();
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    // The file and the options together: a cut-off above the file's Nyquist, or N <= d + s,
    // is as much the option's as the file's.
    throw InputError(file, 0, "",
                     "cannot design from this file" + GivenOptions(o) + ": " + e.what());
  }
}

// The 1-based line of the metadata comment "# key = ..." in `path`, 0 if absent.
int MetadataLine(const std::string& path, const std::string& key) {
  std::istringstream is(ReadFile(path));
  std::string line;
  for (int n = 1; std::getline(is, line); ++n) {
    const size_t k = line.find(key);
    if (line.rfind('#', 0) == 0 && k != std::string::npos && line.find_first_not_of("# ") == k)
      return n;
  }
  return 0;
}

// An option the variant's design does not use is an error, not silently dropped.
void RequireApplicable(const DesignOptions& o, const VariantDescriptor& variant) {
  struct Use {
    const char* flag;
    bool given;
    DesignOption option;
  };
  const std::vector<Use> uses = {{"--period-samples", o.period_given, kOptionPeriod},
                                 {"--fir-taps", o.taps_given, kOptionFirTaps},
                                 {"--cutoff-hz", o.cutoff_given, kOptionCutoff},
                                 {"--window", !o.window.empty(), kOptionWindow},
                                 {"--kaiser-beta", o.beta_given, kOptionKaiserBeta},
                                 {"--memory-order", o.order_given, kOptionMemoryOrder}};
  for (const Use& u : uses) {
    if (!u.given || variant.Takes(u.option)) continue;
    std::string list;
    for (const VariantDescriptor& v : Variants())
      if (v.Takes(u.option)) list += (list.empty() ? "" : ", ") + v.name;
    // A variant without period memory (pid-notch) stores no N to check a period against,
    // so an accepted --period-samples would be dropped silently: it is refused, with why.
    const std::string why = u.option == kOptionPeriod
                                ? ": " + o.variant +
                                      " has no period memory (its design has N = 0 and tracks "
                                      "a reference of any period)"
                                : "";
    throw std::invalid_argument(std::string(u.flag) + " does not apply to " + o.variant + why +
                                " (it applies to " + list + ")");
  }
  // The beta of the window --window sets; any other window has none.
  if (o.beta_given && o.window != "kaiser")
    throw std::invalid_argument(
        "--kaiser-beta is the Kaiser window's beta: it needs --window "
        "kaiser (got " +
        (o.window.empty() ? std::string("no --window") : "--window " + o.window) + ")");
}

// N of a period-memory variant designed from `file` (a model or a response) without
// --period-samples: its own stage's N, which is that stage's period in time only at that
// stage's rate. At another rate it would be a different reference period, so N must be
// given (InputError naming `file`); at the same rate the returned note says where N came from.
std::optional<std::string> DefaultPeriodNote(const DesignOptions& o, const VariantDescriptor& v,
                                             double ts, const std::string& file) {
  if (!v.Takes(kOptionPeriod) || o.period_given) return std::nullopt;
  const PlantPreset& own = GetPlantPreset(v.own_stage);
  const double own_ts = own.spec.sample_period_s;
  const std::string period = std::to_string(own.period_samples);
  if (std::abs(ts - own_ts) <= kSamplePeriodRelTol * std::max(std::abs(ts), std::abs(own_ts)))
    return "N = " + period + ": the period of " + v.name + "'s own stage " + v.own_stage +
           " at this rate (no --period-samples)";
  throw InputError(file, 0, "sample_period_s",
                   "is " + FormatSignificant(ts, 9) + " s (" + FormatSignificant(1.0 / ts, 9) +
                       " Hz), but " + v.name + "'s default N = " + period +
                       " is the period of its own stage " + v.own_stage + " at " +
                       FormatSignificant(1.0 / own_ts, 9) + " Hz: give --period-samples N (2.." +
                       std::to_string(kMaxPeriodSamples) + ") for this rate");
}

ControllerDesign Design(const DesignOptions& o, const FrfCliOptions& frf) {
  const FrfReadOptions frf_read = FrfReadOptionsOf(frf);
  const int given = !o.preset.empty() + !o.model.empty() + !o.etfe.empty() + frf.Given();
  if (given != 1)
    throw std::invalid_argument("give exactly one of --preset, --model, --etfe, --frf");
  const VariantDescriptor& v = FindVariant(o.variant);
  RequireApplicable(o, v);
  if (o.cutoff_given && !(o.cutoff_hz > 0.0 && std::isfinite(o.cutoff_hz)))
    throw std::invalid_argument("--cutoff-hz must be > 0 and below Nyquist, got " +
                                FormatSignificant(o.cutoff_hz, 9));
  if (o.period_given && o.period_samples < 2)
    throw std::invalid_argument("--period-samples must be >= 2, got " +
                                std::to_string(o.period_samples));
  if (o.order_given && o.memory_order != 2 && o.memory_order != 3)
    throw std::invalid_argument("--memory-order must be 2 or 3, got " +
                                std::to_string(o.memory_order));
  if (o.taps_given && o.fir_taps < 1)
    throw std::invalid_argument("--fir-taps must be odd in [1, 2N-1], got " +
                                std::to_string(o.fir_taps));
  if (!o.preset.empty() && GivenOptions(o).empty()) return DesignFromPreset(o.variant, o.preset);
  // A data-based variant's presets are designed from the preset stage's own identification
  // experiment; options change the design only with a model or an ETFE.
  if (!o.preset.empty() && v.needs != DesignInput::kNone)
    throw std::invalid_argument(o.variant + " --preset " + o.preset +
                                " takes no design options (got" + GivenOptions(o).substr(5) +
                                "): its preset is designed from the stage's own "
                                "identification; to design with options, give " +
                                (v.needs == DesignInput::kModel
                                     ? "--model model.json (e.g. rcbench fit)"
                                     : "--etfe etfe.csv (rcbench identify)") +
                                " instead of --preset");
  if (v.needs == DesignInput::kModel && o.model.empty())
    throw std::invalid_argument(o.variant + " needs --model model.json");
  if (v.needs == DesignInput::kEtfe && o.etfe.empty() && !frf.Given())
    throw std::invalid_argument(o.variant + " needs --etfe etfe.csv or --frf frf.csv");
  if (v.needs == DesignInput::kModel && (!o.etfe.empty() || frf.Given()))
    throw std::invalid_argument("variant '" + o.variant +
                                "' is designed from a model; use --model model.json");
  DesignRequest r;
  r.stage = o.preset;
  if (o.period_given) r.period_samples = o.period_samples;
  if (o.taps_given) r.fir_taps = o.fir_taps;
  if (o.cutoff_given) r.cutoff_hz = o.cutoff_hz;
  if (!o.window.empty()) r.window = ParseWindow(o.window);
  if (o.beta_given) r.kaiser_beta = o.kaiser_beta;
  if (o.order_given) r.memory_order = o.memory_order;
  if (!o.etfe.empty()) {
    // The ETFE states the rate (every variant takes it) and its grid M, which is N for a
    // variant with period memory: a --period-samples that says otherwise is refused.
    const FrequencyResponseData etfe =
        ReadEtfeFile(o.etfe, {.require_period_samples = v.needs == DesignInput::kEtfe});
    r.etfe = &etfe;
    r.sample_period_s = etfe.sample_period_s;
    if (v.Takes(kOptionPeriod)) {
      if (etfe.period_samples == 0 && !o.period_given)
        throw InputError(o.etfe, 0, "period_samples",
                         "the ETFE states no '# period_samples = M' (its DFT grid), and " +
                             o.variant +
                             " needs N: give --period-samples or an ETFE from "
                             "rcbench identify");
      if (etfe.period_samples > 0 && o.period_given && o.period_samples != etfe.period_samples)
        throw InputError(o.etfe, MetadataLine(o.etfe, "period_samples"), "period_samples",
                         "is " + std::to_string(etfe.period_samples) + ", but --period-samples " +
                             std::to_string(o.period_samples) + ": " + o.variant +
                             "'s N is the ETFE's period (drop the flag, or identify at N = " +
                             std::to_string(o.period_samples) + ")");
      if (etfe.period_samples > 0) r.period_samples = etfe.period_samples;
    }
    return NamingInput(o.etfe, o, [&] { return v.design_from_request(r); });
  }
  if (frf.Given() && v.needs != DesignInput::kEtfe) {
    // The response states the rate; these variants are designed from specifications.
    r.sample_period_s = ReadFrfFile(frf.path, frf_read).sample_period_s;
    const std::optional<std::string> n_note = DefaultPeriodNote(o, v, *r.sample_period_s, frf.path);
    return NamingInput(frf.path, o, [&] {
      ControllerDesign d = v.design_from_request(r);
      if (n_note) d.notes.push_back(*n_note);
      return d;
    });
  }
  if (frf.Given()) {
    // The response at any spacing, interpolated onto the N-bin grid the inverse needs.
    if (!o.period_given)
      throw std::invalid_argument(o.variant +
                                  " --frf needs --period-samples N: the response is "
                                  "interpolated onto the N-bin grid k / (N Ts)");
    const FrequencyResponseData data = ReadFrfFile(frf.path, frf_read);
    return NamingInput(frf.path, o, [&] {
      const GridInterpolation grid = InterpolateOntoGrid(data, o.period_samples);
      r.etfe = &grid.grid;
      ControllerDesign d = v.design_from_request(r);
      d.notes.push_back("from " + frf.path + ": " + grid.note);
      return d;
    });
  }
  if (!o.model.empty()) {
    // A spec that does not hold at the model's rate (a notch above its Nyquist, ...) is that
    // file's error as much as the spec's.
    const TransferFunction model = ReadModelFile(o.model);
    r.model = &model;
    const std::optional<std::string> n_note =
        DefaultPeriodNote(o, v, model.sample_period_s, o.model);
    return NamingInput(o.model, o, [&] {
      ControllerDesign d = v.design_from_request(r);
      if (n_note) d.notes.push_back(*n_note);
      return d;
    });
  }
  return v.design_from_request(r);  // a preset's specification with options
}

}  // namespace

void RegisterDesign(CLI::App& app) {
  auto* cmd = app.add_subcommand("design", "Design a controller and write design.json");
  auto o = std::make_shared<DesignOptions>();
  cmd->add_option("--variant", o->variant, VariantNameList())
      ->required()
      ->check(CLI::IsMember(VariantNames()));
  std::string stages;
  for (const std::string& p : PlantPresetNames()) stages += (stages.empty() ? "" : " | ") + p;
  cmd->add_option("--preset", o->preset, stages);
  cmd->add_option("--model", o->model, "model.json (zpetc-rc; sample period for the others)");
  cmd->add_option(
      "--etfe", o->etfe,
      "etfe.csv: freq_hz,re,im (fir-inverse-rc; the sample rate and N = M for the others)");
  CLI::Option* period =
      cmd->add_option("--period-samples", o->period_samples,
                      "N, samples per reference period, 2.." + std::to_string(kMaxPeriodSamples) +
                          " (fir-inverse-rc: >= 4)");
  CLI::Option* taps =
      cmd->add_option("--fir-taps", o->fir_taps, "noncausal-fir-rc: FIR length L (odd, <= 2N-1)");
  CLI::Option* cutoff = cmd->add_option("--cutoff-hz", o->cutoff_hz,
                                        "low-pass cut-off (Q, H or H1), > 0 and below Nyquist");
  cmd->add_option("--window", o->window, "rectangular | hann | hamming | blackman | kaiser")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return v.empty() ? "must name a window (rectangular | hann | hamming | blackman | "
                               "kaiser), got ''"
                             : "";
          },
          "WINDOW"));
  CLI::Option* beta = cmd->add_option(
      "--kaiser-beta", o->kaiser_beta,
      "beta of --window kaiser, [0, 100] (default 8): noncausal-fir-rc's F, zpetc-rc's H1, "
      "fir-inverse-rc's inverse window");
  CLI::Option* order =
      cmd->add_option("--memory-order", o->memory_order,
                      "high-order-rc: memory order m, 2 (w = [2, -1], default) or 3 "
                      "(w = [3, -3, 1])");
  // Last: it takes the subcommand's --sample-rate-hz if one is added above.
  const std::shared_ptr<FrfCliOptions> frf = AddFrfOptions(cmd);
  AddOutOption(cmd, o->out, "design.json to write")->required();
  cmd->callback([o, frf, period, taps, cutoff, beta, order] {
    CheckOutputFile("--out", o->out,
                    {{"--model", o->model}, {"--etfe", o->etfe}, {kFrfFlag, frf->path}});
    o->period_given = period->count() > 0;
    o->taps_given = taps->count() > 0;
    o->cutoff_given = cutoff->count() > 0;
    o->beta_given = beta->count() > 0;
    o->order_given = order->count() > 0;
    const ControllerDesign d = Design(*o, *frf);
    MakeController(d);  // the design must build
    WriteDesignFile(o->out, d);
    std::printf("%s (%s): N = %d, Ts = %g s, %zu blocks\n", d.variant.c_str(), d.structure.c_str(),
                d.period_samples, d.sample_period_s, d.blocks.size());
    for (const auto& b : d.blocks)
      std::printf("  %-4s %s\n", b.name.c_str(), Describe(b.tf).substr(0, 100).c_str());
    for (const auto& n : d.notes) std::printf("  note: %s\n", n.c_str());
    std::printf("wrote %s\n", o->out.c_str());
  });
}

}  // namespace rcbench::cli
