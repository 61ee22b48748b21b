#include "plant/frf_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/format.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "plant/etfe_file.h"

namespace rcbench {
namespace {

// A recognised header name and the unit it states (0: none, taken from the options; else the
// enum value of the role's unit: 1 = Hz / linear / degrees, 2 = rad/s / dB / radians).
struct Name {
  const char* name;
  int unit;
};

struct Role {
  const char* what;  // "frequency", for messages
  std::vector<Name> names;
  const char* column_flag;  // the option naming the column
  const char* unit_flag;    // the option giving its unit ("" if it has none)
  const char* units;        // the unit option's values, for messages
  // Unit words a header may carry in brackets, "Frequency (Hz)", "Phase [deg]" (lower case);
  // empty: any bracketed text is a physical unit and ignored ("Re (um/V)").
  std::vector<Name> unit_words = {};
};

const Role kFreq = {"frequency",
                    {{"freq_hz", 1},
                     {"f_hz", 1},
                     {"frequency_hz", 1},
                     {"freq_rad_s", 2},
                     {"omega_rad_s", 2},
                     {"w_rad_s", 2},
                     {"freq", 0},
                     {"frequency", 0},
                     {"f", 0}},
                    kFrfFreqColumnFlag,
                    kFrfFreqUnitFlag,
                    "hz | rad_s",
                    {{"hz", 1}, {"rad/s", 2}, {"rad_s", 2}, {"rad/sec", 2}}};
const Role kRe = {"real part", {{"re", 1}, {"real", 1}}, kFrfReColumnFlag, "", ""};
const Role kIm = {"imaginary part", {{"im", 1}, {"imag", 1}}, kFrfImColumnFlag, "", ""};
const Role kMag = {"magnitude",
                   {{"mag", 1},
                    {"mag_lin", 1},
                    {"magnitude_lin", 1},
                    {"mag_db", 2},
                    {"magnitude_db", 2},
                    {"magnitude", 0},
                    {"gain", 0}},
                   kFrfMagColumnFlag,
                   kFrfMagUnitFlag,
                   "linear | db",
                   {{"lin", 1}, {"linear", 1}, {"abs", 1}, {"db", 2}}};
const Role kPhase = {"phase",
                     {{"phase_deg", 1}, {"phase_rad", 2}, {"phase", 0}},
                     kFrfPhaseColumnFlag,
                     kFrfPhaseUnitFlag,
                     "deg | rad",
                     {{"deg", 1}, {"degrees", 1}, {"\u00b0", 1}, {"rad", 2}, {"radians", 2}}};
const Role kCoherence = {
    "coherence", {{"coherence", 1}, {"coh", 1}, {"gamma2", 1}}, kFrfCoherenceColumnFlag, "", ""};

struct Column {
  int index = -1;  // into the table's columns
  std::string name;
  int unit = 0;  // as Name::unit after the options
};

std::string Have(const CsvTable& t) {
  std::string s;
  for (const std::string& h : t.header) s += (s.empty() ? "" : ",") + h;
  return s;
}

std::string Names(const Role& r) {
  std::string s;
  for (const Name& n : r.names) s += (s.empty() ? "" : ", ") + std::string(n.name);
  return s;
}

// A header cell as a name and a bracketed unit, both in lower case and trimmed:
// "Phase [deg]" -> {"phase", "deg"}; "freq_hz" -> {"freq_hz", ""}.
struct HeaderName {
  std::string base, unit;
};

std::string LowerTrimmed(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

HeaderName ParseHeaderName(const std::string& cell) {
  const std::string s = LowerTrimmed(cell);
  const char close = s.empty() ? '\0' : s.back();
  const std::size_t open = close == ')' ? s.rfind('(') : close == ']' ? s.rfind('[') : s.npos;
  if (open == s.npos || open == 0) return {s, ""};
  return {LowerTrimmed(s.substr(0, open)), LowerTrimmed(s.substr(open + 1, s.size() - open - 2))};
}

// The entry of role.names that `cell` is (by its base name), or null.
const Name* NameOf(const Role& role, const std::string& cell) {
  const std::string base = ParseHeaderName(cell).base;
  for (const Name& n : role.names)
    if (base == n.name) return &n;
  return nullptr;
}

// The unit a header cell states: its name's, or its bracketed unit word's (0 if neither).
int HeaderUnit(const CsvTable& t, const Role& role, const std::string& cell) {
  const Name* n = NameOf(role, cell);
  const int named = n ? n->unit : 0;
  const std::string word = ParseHeaderName(cell).unit;
  if (word.empty() || role.unit_words.empty()) return named;
  int worded = 0;
  std::string allowed;
  for (const Name& w : role.unit_words) {
    if (word == w.name) worded = w.unit;
    allowed += (allowed.empty() ? "" : ", ") + std::string(w.name);
  }
  if (worded == 0)
    throw InputError(t.file, t.header_line, cell,
                     "the " + std::string(role.what) + " unit '" + word +
                         "' is not recognised (allowed in brackets: " + allowed + ")");
  if (named != 0 && named != worded)
    throw InputError(
        t.file, t.header_line, cell,
        "the name and the bracketed unit state different " + std::string(role.what) + " units");
  return worded;
}

// The column of `role`: the one named by the option, else the one header of its table; none
// (nullopt) if neither. `option_unit` is the unit option (0 = not given).
std::optional<Column> Find(const CsvTable& t, const Role& role, const std::string& option_column,
                           int option_unit, bool resolve_unit = true) {
  Column c;
  if (!option_column.empty()) {
    for (std::size_t j = 0; j < t.header.size(); ++j)
      if (t.header[j] == option_column) c.index = static_cast<int>(j);
    if (c.index < 0)
      throw InputError(
          t.file, t.header_line, option_column,
          std::string("missing column named by ") + role.column_flag + " (have: " + Have(t) + ")");
    c.name = option_column;
  } else {
    for (std::size_t j = 0; j < t.header.size(); ++j)
      if (NameOf(role, t.header[j]) != nullptr) {
        if (c.index >= 0)
          throw InputError(t.file, t.header_line, t.header[j],
                           std::string("a second ") + role.what + " column (the first is " +
                               c.name + "); keep one, or choose one with " + role.column_flag);
        c.index = static_cast<int>(j);
        c.name = t.header[j];
      }
    if (c.index < 0) return std::nullopt;
  }
  if (*role.unit_flag == '\0' || !resolve_unit) return c;
  const int header_unit = HeaderUnit(t, role, c.name);
  if (header_unit != 0 && option_unit != 0 && header_unit != option_unit)
    throw InputError(t.file, t.header_line, c.name,
                     "its name states one unit and " + std::string(role.unit_flag) +
                         " another; drop the option or rename the column");
  c.unit = header_unit != 0 ? header_unit : option_unit;
  if (c.unit == 0)
    throw InputError(t.file, t.header_line, c.name,
                     std::string("the ") + role.what +
                         " unit is not given and cannot be told from the header: give " +
                         role.unit_flag + " " + role.units +
                         " or name the column by its unit (recognised: " + Names(role) + ")");
  return c;
}

Column Require(const CsvTable& t, const Role& role, const std::string& option_column,
               int option_unit, const std::string& why) {
  std::optional<Column> c = Find(t, role, option_column, option_unit);
  if (!c)
    throw InputError(t.file, t.header_line, role.what,
                     "no " + std::string(role.what) + " column" + why +
                         " (recognised: " + Names(role) + "; or name it with " + role.column_flag +
                         "; have: " + Have(t) + ")");
  return *c;
}

}  // namespace

double FrfVarianceFromCoherence(double magnitude, double coherence, int averages) {
  if (!(coherence > 0.0 && coherence <= 1.0))
    throw std::invalid_argument("coherence = " + FormatForMessage(coherence) + ", allowed (0, 1]");
  if (averages < 1 || averages > kFrfMaxAverages)
    throw std::invalid_argument("averages = " + std::to_string(averages) + ", allowed [1, " +
                                std::to_string(kFrfMaxAverages) + "]");
  return magnitude * magnitude * (1.0 - coherence) / (averages * coherence);
}

FrequencyResponseData ParseFrfCsv(const std::string& text, const std::string& file,
                                  const FrfReadOptions& o) {
  if (o.averages < 1 || o.averages > kFrfMaxAverages)
    throw std::invalid_argument(std::string(kFrfAveragesFlag) + " must be in [1, " +
                                std::to_string(kFrfMaxAverages) + "], got " +
                                std::to_string(o.averages));
  const CsvTable t = ParseCsv(text, file, {});
  const Column freq = Require(t, kFreq, o.freq_column, static_cast<int>(o.frequency_unit), "");
  const std::optional<Column> re = Find(t, kRe, o.re_column, 0);
  const std::optional<Column> im = Find(t, kIm, o.im_column, 0);
  // Which pair, before the units (a unit error would hide a file with both pairs).
  std::optional<Column> mag = Find(t, kMag, o.mag_column, 0, false);
  std::optional<Column> phase = Find(t, kPhase, o.phase_column, 0, false);
  const bool rect = re || im;
  if (rect && (mag || phase)) {
    const Column& extra = mag ? *mag : *phase;
    throw InputError(file, t.header_line, extra.name,
                     "both re/im (" + (re ? re->name : im->name) + ") and magnitude/phase (" +
                         extra.name + ") columns: give one pair");
  }
  if (rect) {
    if (!re) Require(t, kRe, o.re_column, 0, " beside " + im->name);
    if (!im) Require(t, kIm, o.im_column, 0, " beside " + re->name);
  } else if (mag || phase) {
    if (mag) mag = Find(t, kMag, o.mag_column, static_cast<int>(o.magnitude_unit));
    if (phase) phase = Find(t, kPhase, o.phase_column, static_cast<int>(o.phase_unit));
    if (!mag)
      mag = Require(t, kMag, o.mag_column, static_cast<int>(o.magnitude_unit),
                    " beside " + phase->name);
    if (!phase)
      phase = Require(t, kPhase, o.phase_column, static_cast<int>(o.phase_unit),
                      " beside " + mag->name);
  } else {
    throw InputError(file, t.header_line, "re",
                     "no response columns: give re and im (" + Names(kRe) + "; " + Names(kIm) +
                         ") or a magnitude (" + Names(kMag) + ") with a phase (" + Names(kPhase) +
                         "); have: " + Have(t));
  }
  const std::optional<Column> coh = Find(t, kCoherence, o.coherence_column, 0);
  // Every column is one of these: an unused column is refused, not silently dropped.
  for (std::size_t j = 0; j < t.header.size(); ++j) {
    bool used = false;
    for (const std::optional<Column>* c :
         std::initializer_list<const std::optional<Column>*>{&re, &im, &mag, &phase, &coh})
      used = used || (c->has_value() && (*c)->index == static_cast<int>(j));
    used = used || freq.index == static_cast<int>(j);
    if (!used)
      throw InputError(file, t.header_line, t.header[j],
                       "unknown column (recognised: " + Names(kFreq) + "; " + Names(kRe) + "; " +
                           Names(kIm) + "; " + Names(kMag) + "; " + Names(kPhase) + "; " +
                           Names(kCoherence) + ")");
  }

  const double ts = SamplePeriodOfCsv(t, o.sample_period_s, o.sample_period_origin);
  const double nyquist = 0.5 / ts;
  const std::vector<double>& fcol = t.columns[static_cast<std::size_t>(freq.index)];
  const bool rad_s = freq.unit == static_cast<int>(FrfFrequencyUnit::kRadPerS);
  const std::string funit = rad_s ? " rad/s" : " Hz";
  auto col = [&](const std::optional<Column>& c) -> const std::vector<double>* {
    return c ? &t.columns[static_cast<std::size_t>(c->index)] : nullptr;
  };
  const std::vector<double>*a = col(rect ? re : mag), *b = col(rect ? im : phase), *g2 = col(coh);
  const bool db = mag && mag->unit == static_cast<int>(FrfMagnitudeUnit::kDb);
  const bool degrees = phase && phase->unit == static_cast<int>(FrfPhaseUnit::kDegrees);

  FrequencyResponseData g;
  g.sample_period_s = ts;
  g.period_samples = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const int line = t.row_lines[i];
    const double f_read = rad_s ? fcol[i] / (2.0 * M_PI) : fcol[i];
    if (!(f_read >= 0.0 && f_read <= nyquist * (1.0 + kEtfeSamplePeriodRelTol)))
      throw InputError(file, line, freq.name,
                       "= " + FormatForMessage(fcol[i]) + funit + ", allowed [0, " +
                           FormatForMessage(rad_s ? 2.0 * M_PI * nyquist : nyquist) + "]" + funit +
                           " (0 to Nyquist at the sample rate " + FormatForMessage(1.0 / ts) +
                           " Hz)");
    // A Nyquist row printed with rounding (within kEtfeSamplePeriodRelTol) is Nyquist.
    const double fi = std::min(f_read, nyquist);
    // Also after the conversion: two rad/s values an ulp apart can be one frequency in Hz.
    if (i > 0 && !(fcol[i] > fcol[i - 1] && fi > g.freq_hz.back()))
      throw InputError(file, line, freq.name,
                       "= " + FormatSignificant(fcol[i], kRoundTripDigits) + funit + " after " +
                           FormatSignificant(fcol[i - 1], kRoundTripDigits) + funit + " (line " +
                           std::to_string(t.row_lines[i - 1]) +
                           "): must be strictly ascending (also in Hz)");
    Complex v;
    if (rect) {
      v = Complex((*a)[i], (*b)[i]);
    } else {
      const double m = db ? std::pow(10.0, (*a)[i] / 20.0) : (*a)[i];
      if (!(m >= 0.0 && std::isfinite(m)))
        throw InputError(file, line, mag->name,
                         "= " + FormatForMessage((*a)[i]) +
                             (db ? " dB overflows: allowed below 6000 dB"
                                 : ", allowed a finite magnitude >= 0 (a sign belongs in the "
                                   "phase)"));
      const double ph = degrees ? (*b)[i] * (M_PI / 180.0) : (*b)[i];
      v = std::polar(m, ph);
    }
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag()))
      throw InputError(file, line, (rect ? re : mag)->name,
                       "the response " + FormatForMessage(v.real()) + " + " +
                           FormatForMessage(v.imag()) + "j is not finite");
    double var = 0.0;
    if (g2) {
      if (!((*g2)[i] > 0.0 && (*g2)[i] <= 1.0))
        throw InputError(file, line, coh->name,
                         "= " + FormatForMessage((*g2)[i]) +
                             ", allowed (0, 1] (magnitude-squared coherence; 0 carries no "
                             "information about the response)");
      var = FrfVarianceFromCoherence(std::abs(v), (*g2)[i], o.averages);
      if (!std::isfinite(var))
        throw InputError(file, line, coh->name,
                         "= " + FormatForMessage((*g2)[i]) + " gives a variance that overflows");
    }
    g.freq_hz.push_back(fi);
    g.value.push_back(v);
    g.variance.push_back(var);
  }
  return g;
}

FrequencyResponseData ReadFrfFile(const std::string& path, const FrfReadOptions& options) {
  return ParseFrfCsv(ReadFile(path), path, options);
}

GridInterpolation InterpolateOntoGrid(const FrequencyResponseData& d, int n) {
  constexpr int kMaxGrid = 10000000;  // as etfe.csv's period_samples
  if (n < 4 || n > kMaxGrid)
    throw std::invalid_argument("the N-bin grid needs N in [4, " + std::to_string(kMaxGrid) +
                                "], got " + std::to_string(n));
  const double ts = d.sample_period_s;
  if (!(ts > 0.0 && std::isfinite(ts)))
    throw std::invalid_argument("sample_period_s = " + FormatForMessage(ts) +
                                ", allowed finite > 0");
  const std::size_t k_points = d.size();
  if (k_points < 2 || d.value.size() != k_points || d.variance.size() != k_points)
    throw std::invalid_argument(
        "the response needs at least 2 points with one value and one "
        "variance each, got " +
        std::to_string(k_points));
  const int half = n / 2;
  const double df = 1.0 / (n * ts);
  const double lo = d.freq_hz.front(), hi = d.freq_hz.back();
  // A bin within kEtfeGridRelTol of the data's ends counts as covered (17-digit files).
  const double slack = kEtfeGridRelTol * df;
  if (lo > df + slack || hi < half * df - slack)
    throw std::invalid_argument(
        "the response covers [" + FormatForMessage(lo) + ", " + FormatForMessage(hi) +
        "] Hz, but the " + std::to_string(n) + "-bin grid needs bins 1.." + std::to_string(half) +
        ", [" + FormatForMessage(df) + ", " + FormatForMessage(half * df) +
        "] Hz (f_k = k / (N Ts)): it is not extrapolated; measure from at most " +
        FormatForMessage(df) + " Hz up to " + FormatForMessage(half * df) +
        " Hz, or choose another N");
  std::vector<double> logmag(k_points), phase(k_points);
  for (std::size_t i = 0; i < k_points; ++i) {
    const Complex v = d.value[i];
    if (!(std::abs(v) > 0.0 && std::isfinite(std::abs(v))))
      throw std::invalid_argument(
          "the response at " + FormatForMessage(d.freq_hz[i]) + " Hz is " +
          FormatForMessage(std::abs(v)) +
          " in magnitude: log-magnitude interpolation needs finite |G| > 0");
    logmag[i] = std::log(std::abs(v));
    phase[i] = std::arg(v);
    if (i > 0) phase[i] += 2.0 * M_PI * std::round((phase[i - 1] - phase[i]) / (2.0 * M_PI));
  }
  GridInterpolation out;
  FrequencyResponseData& g = out.grid;
  g.sample_period_s = ts;
  g.period_samples = n;
  const int first = lo <= slack ? 0 : 1;
  std::size_t j = 0;  // d.freq_hz[j] <= f < d.freq_hz[j + 1]
  for (int k = first; k <= half; ++k) {
    const double f = std::clamp(k * df, lo, hi);
    while (j + 2 < k_points && d.freq_hz[j + 1] <= f) ++j;
    const double f0 = d.freq_hz[j], f1 = d.freq_hz[j + 1];
    const double t = std::clamp((f - f0) / (f1 - f0), 0.0, 1.0);
    const bool on_point = std::abs(f - f0) <= slack || std::abs(f - f1) <= slack;
    Complex v;
    double var;
    if (on_point) {
      const std::size_t i = std::abs(f - f0) <= slack ? j : j + 1;
      v = d.value[i];
      var = d.variance[i];
    } else {
      v = std::polar(std::exp((1 - t) * logmag[j] + t * logmag[j + 1]),
                     (1 - t) * phase[j] + t * phase[j + 1]);
      var = (1 - t) * d.variance[j] + t * d.variance[j + 1];
      ++out.interpolated_bins;
    }
    g.bin.push_back(k);
    g.freq_hz.push_back(k * df);
    g.value.push_back(v);
    g.variance.push_back(var);
  }
  out.note = "interpolated " + std::to_string(out.interpolated_bins) + " of " +
             std::to_string(g.size()) + " bins of the " + std::to_string(n) +
             "-bin grid from the response's " + std::to_string(k_points) +
             " points (log-magnitude and unwrapped phase, linear in frequency)" +
             (first == 1 ? "; bin 0 (DC) not measured" : "");
  return out;
}

}  // namespace rcbench
