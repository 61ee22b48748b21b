#include "variants/long_memory.h"

#include <stdexcept>

#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {

const std::vector<std::string>& FirMemoryVariants() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const VariantDescriptor& d : Variants())
      if (d.design_at_period) v.push_back(d.name);
    return v;
  }();
  return names;
}

ControllerDesign DesignFirMemoryVariantAtPeriod(const std::string& variant, int period_samples) {
  const VariantDescriptor& d = FindVariant(variant);
  if (!d.design_at_period) {
    std::string known;
    for (const std::string& v : FirMemoryVariants()) known += (known.empty() ? "" : ", ") + v;
    throw std::invalid_argument("DesignFirMemoryVariantAtPeriod: variant '" + variant +
                                "' has no long FIR memory; allowed: " + known);
  }
  return d.design_at_period(kLongMemoryStage, period_samples);
}

std::size_t FirMemoryTaps(const ControllerDesign& d) {
  if (d.blocks.Is<Fig2RcBlocks>()) {
    const Fig2RcBlocks& b = d.blocks.As<Fig2RcBlocks>("FirMemoryTaps");
    return b.h1.num.size() + b.h3.num.size();
  }
  if (d.blocks.Is<ParallelRcBlocks>())
    return d.blocks.As<ParallelRcBlocks>("FirMemoryTaps").h.num.size();
  return 0;
}

}  // namespace rcbench
