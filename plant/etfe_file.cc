#include "plant/etfe_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/format.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/input_error.h"

namespace rcbench {
namespace {

bool Agree(double a, double b) { return std::abs(a / b - 1.0) <= kEtfeSamplePeriodRelTol; }

int LineOf(const CsvTable& t, const std::string& key) {
  const auto it = t.metadata_lines.find(key);
  return it == t.metadata_lines.end() ? 0 : it->second;
}

std::string Period(double ts) {
  return FormatForMessage(ts) + " s (" + FormatForMessage(1.0 / ts) + " Hz)";
}

}  // namespace

double SamplePeriodOfCsv(const CsvTable& t, double caller_period_s, const std::string& origin) {
  const std::string& file = t.file;
  // The sample period: sample_period_s, sample_rate_hz (equal if both), else the caller's.
  const std::optional<double> fs = MetadataNumber(t, "sample_rate_hz", 1e-6, 1e12);
  const std::optional<double> tsm = MetadataNumber(t, "sample_period_s", 1e-12, 1e6);
  if (fs && tsm && !Agree(*tsm, 1.0 / *fs))
    throw InputError(file, LineOf(t, "sample_period_s"), "sample_period_s",
                     "= " + FormatForMessage(*tsm) +
                         " s, but sample_rate_hz = " + FormatForMessage(*fs) + " Hz (line " +
                         std::to_string(LineOf(t, "sample_rate_hz")) + ") is " + Period(1.0 / *fs) +
                         "; the two must agree to " + FormatForMessage(kEtfeSamplePeriodRelTol) +
                         " relative");
  double ts = 0.0;
  if (tsm || fs) {
    ts = tsm ? *tsm : 1.0 / *fs;
    const std::string key = tsm ? "sample_period_s" : "sample_rate_hz";
    if (caller_period_s > 0.0 && !Agree(ts, caller_period_s))
      throw InputError(file, LineOf(t, key), key,
                       "is " + Period(ts) + ", but " + origin + " is " + Period(caller_period_s) +
                           "; they must agree to " + FormatForMessage(kEtfeSamplePeriodRelTol) +
                           " relative");
  } else if (caller_period_s > 0.0) {
    ts = caller_period_s;
  } else {
    throw InputError(file, 1, "sample_rate_hz",
                     "sample rate unknown: the file needs a '# sample_rate_hz = F' or "
                     "'# sample_period_s = Ts' line before the header" +
                         (origin.empty() ? std::string() : " (or give " + origin + ")"));
  }
  return ts;
}

FrequencyResponseData ParseEtfeCsv(const std::string& text, const std::string& file,
                                   const EtfeReadOptions& o) {
  const CsvTable t = ParseCsv(text, file, {"freq_hz", "re", "im"});
  bool has_var = false, has_bin = false;
  for (const std::string& h : t.header) {
    has_var = has_var || h == "var";
    has_bin = has_bin || h == "bin";
    if (h != "freq_hz" && h != "re" && h != "im" && h != "var" && h != "bin")
      throw InputError(file, t.header_line, h,
                       "unknown column (allowed: freq_hz, re, im, var, bin)");
  }

  const double ts = SamplePeriodOfCsv(t, o.sample_period_s, o.sample_period_origin);
  const std::optional<long> m = MetadataInteger(t, "period_samples", 2, 10000000);
  if (!m && o.require_period_samples)
    throw InputError(file, 1, "period_samples",
                     "metadata '# period_samples = M' missing (the ETFE's DFT grid: bin k is at "
                     "k / (M Ts))");
  if (!m && has_bin)
    throw InputError(file, t.header_line, "bin",
                     "needs the metadata '# period_samples = M' (bin k is at k / (M Ts))");

  FrequencyResponseData g;
  g.sample_period_s = ts;
  g.period_samples = m ? static_cast<int>(*m) : 0;
  const std::vector<double>& f = t.Column("freq_hz");
  const std::vector<double>& re = t.Column("re");
  const std::vector<double>& im = t.Column("im");
  const std::vector<double>* var = has_var ? &t.Column("var") : nullptr;
  const std::vector<double>* bin = has_bin ? &t.Column("bin") : nullptr;
  const double nyquist = 0.5 / ts;
  const long half = m ? *m / 2 : 0;
  std::vector<int> bin_line(m ? static_cast<std::size_t>(half) + 1 : 0, 0);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const int line = t.row_lines[i];
    if (!(f[i] >= 0.0 && f[i] <= nyquist * (1.0 + kEtfeSamplePeriodRelTol)))
      throw InputError(file, line, "freq_hz",
                       "= " + FormatForMessage(f[i]) + " Hz, allowed [0, " +
                           FormatForMessage(nyquist) + "] Hz (0 to Nyquist at the sample rate " +
                           FormatForMessage(1.0 / ts) + " Hz)");
    if (var && !((*var)[i] >= 0.0))
      throw InputError(file, line, "var", "= " + FormatForMessage((*var)[i]) + ", allowed >= 0");
    if (m) {
      const double k_of_f = f[i] * static_cast<double>(*m) * ts;
      double k = std::round(k_of_f);
      if (bin) k = (*bin)[i];
      if (!(k == std::floor(k) && k >= 0.0 && k <= static_cast<double>(half)))
        throw InputError(
            file, line, bin ? "bin" : "freq_hz",
            (bin ? "= " + FormatForMessage(k)
                 : "= " + FormatForMessage(f[i]) + " Hz is bin " + FormatForMessage(k)) +
                ", allowed a whole number in [0, " + std::to_string(half) +
                "] (period_samples M = " + std::to_string(*m) + ")");
      if (!(std::abs(k_of_f - k) <= kEtfeGridRelTol * std::max(k, 1.0)))
        throw InputError(file, line, "freq_hz",
                         "= " + FormatForMessage(f[i]) + " Hz is not " +
                             (bin ? "bin " + FormatForMessage(k) + "'s frequency "
                                  : std::string("on the grid ")) +
                             "k / (M Ts) = " +
                             (bin ? FormatForMessage(k / (*m * ts)) + " Hz"
                                  : "k x " + FormatForMessage(1.0 / (*m * ts)) + " Hz") +
                             " (period_samples M = " + std::to_string(*m) +
                             ", Ts = " + FormatForMessage(ts) + " s; allowed relative difference " +
                             FormatForMessage(kEtfeGridRelTol) + ")");
      int& first = bin_line[static_cast<std::size_t>(k)];
      if (first != 0)
        throw InputError(file, line, bin ? "bin" : "freq_hz",
                         "bin " + FormatForMessage(k) + " appears twice (first at line " +
                             std::to_string(first) + "); each bin has one value");
      first = line;
      g.bin.push_back(static_cast<int>(k));
    }
    if (i > 0 && !(f[i] > f[i - 1]))
      throw InputError(file, line, "freq_hz",
                       "= " + FormatForMessage(f[i]) + " Hz after " + FormatForMessage(f[i - 1]) +
                           " Hz (line " + std::to_string(t.row_lines[i - 1]) +
                           "): must be strictly ascending");
    g.freq_hz.push_back(f[i]);
    g.value.emplace_back(re[i], im[i]);
    g.variance.push_back(var ? (*var)[i] : 0.0);
  }
  return g;
}

FrequencyResponseData ReadEtfeFile(const std::string& path, const EtfeReadOptions& options) {
  return ParseEtfeCsv(ReadFile(path), path, options);
}

std::string FormatEtfeCsv(const FrequencyResponseData& g,
                          const std::map<std::string, std::string>& extra) {
  const std::size_t n = g.size();
  const bool grid = g.period_samples > 0;
  if (g.value.size() != n || g.variance.size() != n || (grid && g.bin.size() != n))
    throw std::invalid_argument("FormatEtfeCsv: freq_hz, value, variance (and bin) sizes differ");
  if (!(g.sample_period_s > 0.0 && std::isfinite(g.sample_period_s)))
    throw std::invalid_argument("FormatEtfeCsv: sample_period_s must be finite and > 0");
  std::vector<double> re(n), im(n), bin;
  for (std::size_t i = 0; i < n; ++i) re[i] = g.value[i].real(), im[i] = g.value[i].imag();
  std::map<std::string, std::string> meta = extra;
  meta["sample_rate_hz"] = FormatRateOfPeriod(g.sample_period_s);
  meta["sample_period_s"] = FormatShortest(g.sample_period_s);
  if (!grid)
    return FormatCsv({"freq_hz", "re", "im", "var"}, {g.freq_hz, re, im, g.variance}, meta);
  meta["period_samples"] = std::to_string(g.period_samples);
  bin.assign(g.bin.begin(), g.bin.end());
  return FormatCsv({"freq_hz", "re", "im", "var", "bin"}, {g.freq_hz, re, im, g.variance, bin},
                   meta);
}

void WriteEtfeFile(const std::string& path, const FrequencyResponseData& g,
                   const std::map<std::string, std::string>& extra) {
  WriteFileAtomic(path, FormatEtfeCsv(g, extra));
}

}  // namespace rcbench
