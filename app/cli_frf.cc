#include "app/cli_frf.h"

#include <stdexcept>

#include "app/commands.h"
#include "core/format.h"

namespace rcbench::cli {

std::shared_ptr<FrfCliOptions> AddFrfOptions(CLI::App* cmd) {
  auto o = std::make_shared<FrfCliOptions>();
  FrfReadOptions& r = o->read;
  cmd->add_option(kFrfFlag, o->path,
                  "frf.csv, a measured frequency response: a frequency column (Hz or rad/s), "
                  "re/im or magnitude (linear or dB) and phase (deg or rad), optional "
                  "coherence (docs/identification.md)");
  auto& s = o->sub_options;
  s.push_back(cmd->add_option(kFrfFreqColumnFlag, r.freq_column,
                              "--frf: the frequency column (default: by header name)"));
  s.push_back(cmd->add_option(kFrfFreqUnitFlag, o->freq_unit, "--frf: frequency unit, hz | rad_s")
                  ->check(CLI::IsMember({"hz", "rad_s"})));
  s.push_back(cmd->add_option(kFrfReColumnFlag, r.re_column, "--frf: the real-part column"));
  s.push_back(cmd->add_option(kFrfImColumnFlag, r.im_column, "--frf: the imaginary-part column"));
  s.push_back(cmd->add_option(kFrfMagColumnFlag, r.mag_column, "--frf: the magnitude column"));
  s.push_back(cmd->add_option(kFrfMagUnitFlag, o->mag_unit, "--frf: magnitude unit, linear | db")
                  ->check(CLI::IsMember({"linear", "db"})));
  s.push_back(cmd->add_option(kFrfPhaseColumnFlag, r.phase_column, "--frf: the phase column"));
  s.push_back(cmd->add_option(kFrfPhaseUnitFlag, o->phase_unit, "--frf: phase unit, deg | rad")
                  ->check(CLI::IsMember({"deg", "rad"})));
  s.push_back(cmd->add_option(kFrfCoherenceColumnFlag, r.coherence_column,
                              "--frf: the coherence column (gamma^2 in (0, 1])"));
  s.push_back(cmd->add_option(kFrfAveragesFlag, r.averages,
                              "--frf: the analyzer's number of averages behind the coherence, "
                              "[1, " +
                                  std::to_string(kFrfMaxAverages) + "] (default " +
                                  std::to_string(kFrfDefaultAverages) + ")")
                  ->check(CLI::Range(1, kFrfMaxAverages)));
  o->rate = cmd->get_option_no_throw("--sample-rate-hz");
  if (o->rate == nullptr) {
    // Only --frf uses it: given without --frf it is refused like the --frf-* options.
    o->rate = cmd->add_option("--sample-rate-hz", o->own_rate_hz,
                              "sample rate of --frf (else its metadata)")
                  ->check(FiniteRange(kMinSampleRateHz, kMaxSampleRateHz));
    s.push_back(o->rate);
  }
  return o;
}

FrfReadOptions FrfReadOptionsOf(const FrfCliOptions& o) {
  if (!o.Given())
    for (const CLI::Option* opt : o.sub_options)
      if (opt->count() > 0)
        throw std::invalid_argument(opt->get_name() + " describes a frf.csv: it needs " + kFrfFlag +
                                    " FILE");
  FrfReadOptions r = o.read;
  r.frequency_unit = o.freq_unit == "hz"      ? FrfFrequencyUnit::kHz
                     : o.freq_unit == "rad_s" ? FrfFrequencyUnit::kRadPerS
                                              : FrfFrequencyUnit::kFromHeader;
  r.magnitude_unit = o.mag_unit == "linear" ? FrfMagnitudeUnit::kLinear
                     : o.mag_unit == "db"   ? FrfMagnitudeUnit::kDb
                                            : FrfMagnitudeUnit::kFromHeader;
  r.phase_unit = o.phase_unit == "deg"   ? FrfPhaseUnit::kDegrees
                 : o.phase_unit == "rad" ? FrfPhaseUnit::kRadians
                                         : FrfPhaseUnit::kFromHeader;
  if (o.rate != nullptr && o.rate->count() > 0) {
    const double fs = o.rate->as<double>();
    r.sample_period_s = 1.0 / fs;
    r.sample_period_origin = "--sample-rate-hz " + FormatForMessage(fs);
  } else {
    r.sample_period_origin = "--sample-rate-hz F";
  }
  return r;
}

}  // namespace rcbench::cli
