#include "verify/noise_study.h"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "variants/presets.h"
#include "verify/claims.h"
#include "verify/papers.h"
#include "verify/reference.h"

namespace rcbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double CrossingSigma(const std::vector<double>& sigma, const std::vector<double>& v, double level) {
  for (std::size_t i = 0; i + 1 < v.size() && i + 1 < sigma.size(); ++i) {
    const double a = v[i] - level, b = v[i + 1] - level;
    if (!std::isfinite(a) || !std::isfinite(b)) return kNaN;
    if (a == 0.0) return sigma[i];
    if ((a < 0.0) != (b < 0.0)) {
      const double t = a / (a - b);
      return std::exp(std::log(sigma[i]) + t * (std::log(sigma[i + 1]) - std::log(sigma[i])));
    }
  }
  return kNaN;
}

NoiseStudy RunNoiseStudy(const NoiseStudyOptions& o) {
  if (!(o.sigma_min_um > 0.0 && o.sigma_min_um < o.sigma_max_um && std::isfinite(o.sigma_max_um)))
    throw std::invalid_argument("noise study: sigma range [" + std::to_string(o.sigma_min_um) +
                                ", " + std::to_string(o.sigma_max_um) +
                                "] um, allowed 0 < min < max, finite");
  if (o.points < 2) throw std::invalid_argument("noise study: points must be >= 2");
  if (o.seeds < 1) throw std::invalid_argument("noise study: seeds must be >= 1");
  NoiseStudy s;
  for (int i = 0; i < o.points; ++i)
    s.sigma_um.push_back(o.sigma_min_um *
                         std::pow(o.sigma_max_um / o.sigma_min_um, double(i) / (o.points - 1)));
  // Per-seed e_rms for the paired ratios: key "variant|reference", [sigma][seed].
  std::map<std::string, std::vector<std::vector<double>>> per_seed;
  for (const std::string& v : VariantNames()) {
    const std::string stage = OwnPreset(v);
    const ControllerDesign d = DesignFromPreset(v, stage);
    const ClaimConditions base = SensorConditions(stage);  // its ADC step kept
    for (const std::string& r : PaperReferences(stage)) {
      const ReferenceSpec ref = ParseReference(r);
      NoiseCurve c{stage, v, r, {}, {}};
      auto& runs = per_seed[v + "|" + ref.kind];
      for (double sigma : s.sigma_um) {
        ClaimConditions cond = base;
        cond.noise.sensor_std_um = sigma;
        std::vector<double> e;
        for (int k = 0; k < o.seeds; ++k)
          e.push_back(
              RunTracking(d, stage, ref, cond, o.periods, 7 + static_cast<unsigned long long>(k))
                  .metrics.e_rms_pct);
        double mean = 0.0, ss = 0.0;
        for (double x : e) mean += x / e.size();
        for (double x : e) ss += (x - mean) * (x - mean);
        c.e_rms_pct.push_back(mean);
        c.standard_error.push_back(e.size() > 1 ? std::sqrt(ss / (e.size() - 1) / e.size()) : 0.0);
        runs.push_back(std::move(e));
      }
      s.curves.push_back(std::move(c));
    }
  }
  for (const char* kind : {"sine", "triangle"}) {
    const std::string k = kind;
    auto ratio = [&](const std::string& a, const std::string& b, const std::string& name) {
      const auto ia = per_seed.find(a + "|" + k), ib = per_seed.find(b + "|" + k);
      if (ia == per_seed.end() || ib == per_seed.end()) return;
      NoiseOrder ord{k, name, {}, kNaN};
      for (std::size_t i = 0; i < s.sigma_um.size(); ++i) {
        double m = 0.0;
        for (int j = 0; j < o.seeds; ++j) m += ia->second[i][j] / ib->second[i][j] / o.seeds;
        ord.ratio.push_back(m);
      }
      ord.flip_sigma_um = CrossingSigma(s.sigma_um, ord.ratio, 1.0);
      s.orders.push_back(std::move(ord));
    };
    const std::vector<std::string>& order = Paper002().best_first;
    for (std::size_t i = 0; i + 1 < order.size(); ++i)
      ratio(order[i], order[i + 1], RatioIdWord(order[i]) + "_over_" + RatioIdWord(order[i + 1]));
  }
  for (const NoiseCurve& c : s.curves) {
    if (c.stage != Paper000().stage || c.reference != Paper000().table1_reference) continue;
    for (const PrintedTracking& row : Paper000().table1)
      if (row.variant == c.variant)
        s.table1.push_back(
            {c.variant, row.e_rms_pct, CrossingSigma(s.sigma_um, c.e_rms_pct, row.e_rms_pct)});
  }
  return s;
}

void AppendNoiseStudy(const NoiseStudy& s, ResultSet& r) {
  auto put = [&](const std::string& id, double v, const std::string& note = "") {
    r.results.push_back({id, v, note});
  };
  for (std::size_t i = 0; i < s.sigma_um.size(); ++i)
    put("noise/sigma/" + std::to_string(i) + "_um", s.sigma_um[i],
        "white sensor noise of the study's point " + std::to_string(i) + " (ADC step kept)");
  for (const NoiseCurve& c : s.curves)
    for (std::size_t i = 0; i < c.e_rms_pct.size(); ++i)
      put("noise/" + c.stage + "/" + c.variant + "/" + c.reference + "/" + std::to_string(i) +
              "/e_rms_pct",
          c.e_rms_pct[i], "mean over the seeds at noise/sigma/" + std::to_string(i) + "_um");
  for (const NoiseOrder& o : s.orders) {
    const std::string b = "noise/order/" + o.reference + "/" + o.name + "/";
    for (std::size_t i = 0; i < o.ratio.size(); ++i)
      put(b + std::to_string(i), o.ratio[i], "mean of the paired per-seed ratios");
    put(b + "flip_sigma_um", o.flip_sigma_um,
        "sigma where the ratio first crosses 1 (null: not between the study's ends)");
  }
  for (const NoiseTable1& t : s.table1)
    put("noise/table1/" + t.variant + "/sigma_um", t.sigma_um,
        "sigma where e_rms reaches Table I's " + std::to_string(t.paper_e_rms_pct) +
            " % (null: not between the study's ends)");
}

}  // namespace rcbench
