#include "verify/reference.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <regex>
#include <stdexcept>

#include "core/format.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "verify/loop.h"

namespace rcbench {
namespace {

std::string Format(double v) { return FormatSignificant(v, 9); }

constexpr const char* kForms = "allowed: sine:<f>Hz:<A>um, triangle:<f>Hz:<A>um, csv:<file>";

double ParseQuantity(const std::string& tok, const std::string& what,
                     std::initializer_list<std::pair<const char*, double>> units) {
  for (auto [suffix, scale] : units) {
    const std::string s = suffix;
    if (tok.size() > s.size() && tok.compare(tok.size() - s.size(), s.size(), s) == 0) {
      const std::string num = tok.substr(0, tok.size() - s.size());
      // Decimal text only: std::stod read "0x14Hz" as 20 Hz.
      static const std::regex decimal("[+]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?");
      size_t used = 0;
      double v = 0;
      try {
        if (std::regex_match(num, decimal)) v = std::stod(num, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != num.size() || !std::isfinite(v) || !(v > 0))
        throw std::invalid_argument("reference " + what + " '" + tok +
                                    "' must be a positive decimal number");
      return v * scale;
    }
  }
  throw std::invalid_argument("reference " + what + " '" + tok + "' has no unit (" + kForms + ")");
}

}  // namespace

ReferenceSpec ParseReference(const std::string& text) {
  ReferenceSpec r;
  r.text = text;
  const size_t c1 = text.find(':');
  if (c1 == std::string::npos) throw std::invalid_argument("reference '" + text + "': " + kForms);
  r.kind = text.substr(0, c1);
  const std::string rest = text.substr(c1 + 1);
  if (r.kind == "csv") {
    if (rest.empty()) throw std::invalid_argument("reference '" + text + "': csv needs a file");
    const CsvTable t = ReadCsv(rest, {"r_um"});
    r.file = rest;
    const std::optional<double> fs = MetadataNumber(t, "sample_rate_hz", 1e-6, 1e12);
    const std::optional<double> ts = MetadataNumber(t, "sample_period_s", 1e-12, 1e6);
    if (fs && ts && !(std::abs(*fs * *ts - 1.0) <= kSamplePeriodRelTol))
      throw InputError(rest, t.metadata_lines.at("sample_period_s"), "sample_period_s",
                       "= " + Format(*ts) + " s, but sample_rate_hz = " + Format(*fs) +
                           " Hz: the two must agree (to " + Format(kSamplePeriodRelTol) +
                           " relative)");
    if (fs || ts) {
      r.file_rate_key = ts ? "sample_period_s" : "sample_rate_hz";
      r.file_sample_period_s = ts ? *ts : 1.0 / *fs;
      r.file_rate_line = t.metadata_lines.at(r.file_rate_key);
    }
    r.samples_um = t.Column("r_um");
    if (r.samples_um.size() < 2)
      throw std::invalid_argument("reference csv '" + rest + "' needs >= 2 rows (one period)");
    double peak = 0;
    for (double x : r.samples_um) peak = std::max(peak, std::abs(x));
    if (!(peak <= kMaxReferenceAmplitudeUm))
      throw std::invalid_argument("reference csv '" + rest + "': peak " + Format(peak) +
                                  " um; allowed at most 1e6 um");
    r.amplitude_um = peak;
    return r;
  }
  if (r.kind != "sine" && r.kind != "triangle")
    throw std::invalid_argument("reference kind '" + r.kind + "' is unknown (" + kForms + ")");
  const size_t c2 = rest.find(':');
  if (c2 == std::string::npos) throw std::invalid_argument("reference '" + text + "': " + kForms);
  r.freq_hz = ParseQuantity(rest.substr(0, c2), "frequency", {{"kHz", 1e3}, {"Hz", 1.0}});
  r.amplitude_um = ParseQuantity(rest.substr(c2 + 1), "amplitude", {{"nm", 1e-3}, {"um", 1.0}});
  if (!(r.amplitude_um <= kMaxReferenceAmplitudeUm))
    throw std::invalid_argument("reference '" + text + "': amplitude " + Format(r.amplitude_um) +
                                " um; allowed (0, 1e6] um");
  return r;
}

void RequireReferenceSamplePeriod(const ReferenceSpec& r, double ts, const std::string& origin) {
  if (r.kind != "csv" || r.file_sample_period_s == 0.0) return;
  const double f = r.file_sample_period_s;
  if (std::abs(f / ts - 1.0) <= kSamplePeriodRelTol) return;
  throw InputError(r.file, r.file_rate_line, r.file_rate_key,
                   "is " + Format(1.0 / f) + " Hz (Ts = " + Format(f) + " s), but " + origin +
                       " is " + Format(1.0 / ts) + " Hz (Ts = " + Format(ts) +
                       " s): a csv reference is one period of samples at the simulation rate");
}

ReferenceSpec WithFrequency(ReferenceSpec r, double freq_hz) {
  if (r.kind == "csv") throw std::invalid_argument("a csv reference has a fixed period");
  if (!(freq_hz > 0)) throw std::invalid_argument("reference frequency must be > 0");
  r.freq_hz = freq_hz;
  return r;
}

double ReferencePeriodSamples(const ReferenceSpec& r, double ts) {
  if (r.kind == "csv") return static_cast<double>(r.samples_um.size());
  return 1.0 / (r.freq_hz * ts);
}

std::vector<double> ReferenceSamples(const ReferenceSpec& r, double ts, long count) {
  if (count < 0) throw std::invalid_argument("ReferenceSamples: count must be >= 0");
  std::vector<double> x(static_cast<size_t>(count));
  if (r.kind == "csv") {
    for (long n = 0; n < count; ++n) x[n] = r.samples_um[n % r.samples_um.size()];
    return x;
  }
  for (long n = 0; n < count; ++n) {
    // Phase in cycles, reduced exactly for long runs.
    const double cyc = static_cast<double>(n) * ts * r.freq_hz;
    const double ph = cyc - std::floor(cyc);
    if (r.kind == "sine") {
      x[n] = r.amplitude_um * std::sin(2.0 * std::numbers::pi * ph);
    } else {
      const double tri = ph < 0.25 ? 4 * ph : (ph < 0.75 ? 2 - 4 * ph : 4 * ph - 4);
      x[n] = r.amplitude_um * tri;
    }
  }
  return x;
}

}  // namespace rcbench
