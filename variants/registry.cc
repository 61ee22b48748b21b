#include "variants/registry.h"

#include <cmath>
#include <stdexcept>

#include "core/format.h"

namespace rcbench {

// Each variant's descriptor, defined in its own file.
VariantDescriptor PidNotchVariant();        // variants/pid_notch.cc
VariantDescriptor StandardRcVariant();      // variants/standard_rc.cc
VariantDescriptor NoncausalFirRcVariant();  // variants/noncausal_fir_rc.cc
VariantDescriptor ZpetcRcVariant();         // variants/zpetc_rc.cc
VariantDescriptor FirInverseRcVariant();    // variants/fir_inverse_rc.cc
VariantDescriptor OddHarmonicRcVariant();   // variants/odd_harmonic_rc.cc
VariantDescriptor HighOrderRcVariant();     // variants/high_order_rc.cc

const std::vector<VariantDescriptor>& Variants() {
  static const std::vector<VariantDescriptor> kVariants = {
      PidNotchVariant(),     StandardRcVariant(),    NoncausalFirRcVariant(), ZpetcRcVariant(),
      FirInverseRcVariant(), OddHarmonicRcVariant(), HighOrderRcVariant(),
  };
  return kVariants;
}

double DataGainScale(const MeasuredPlant& m, const std::string& who) {
  if (!m.fitted_model) throw std::invalid_argument(who + "'s data rule needs a fitted model");
  const double g0 = m.fitted_model->AtOmega(0.0).real();
  if (!(g0 > 0.0) || !std::isfinite(g0))
    throw std::invalid_argument(who +
                                "'s data rule needs a positive, finite DC gain; the model's is " +
                                FormatForMessage(g0));
  return kPaper002DcGainUmPerV / g0;
}

std::string VariantNameList() {
  std::string s;
  for (const VariantDescriptor& v : Variants()) s += (s.empty() ? "" : ", ") + v.name;
  return s;
}

const VariantDescriptor& FindVariant(const std::string& name) {
  for (const VariantDescriptor& v : Variants())
    if (v.name == name) return v;
  throw std::invalid_argument("unknown variant '" + name + "' (allowed: " + VariantNameList() +
                              ")");
}

}  // namespace rcbench
