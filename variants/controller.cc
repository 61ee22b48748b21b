#include "variants/controller.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {

void CheckBlockScale(const ControllerDesign& d) {
  for (const NamedBlock& b : d.blocks) {
    bool in_den = false;
    const int k = CoefficientAboveScale(b.tf, &in_den);
    if (k < 0) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.9g x |den[0]|",
                  std::abs((in_den ? b.tf.den : b.tf.num)[k] / b.tf.den[0]));
    throw std::invalid_argument(d.variant + ": the design's block " + b.name + " has " +
                                (in_den ? "den[" : "num[") + std::to_string(k) + "] = " + buf +
                                ", allowed at most 1e100 x |den[0]| (kMaxCoefficientRatio): "
                                "the specification's gains are too large");
  }
}

const TransferFunction& ControllerDesign::Block(const std::string& name) const {
  for (const NamedBlock& b : blocks)
    if (b.name == name) return b.tf;
  std::string have;
  for (const NamedBlock& b : blocks) have += (have.empty() ? "" : ", ") + b.name;
  throw std::invalid_argument("design '" + variant + "' has no block '" + name + "' (has: " + have +
                              ")");
}

bool ControllerDesign::HasBlock(const std::string& name) const {
  return blocks.Find(name) != nullptr;
}

TransferFunction ControllerLaw(const ControllerDesign& d) {
  const StructureDescriptor& s = FindStructure(d.structure);
  return s.law(s.parts(d));
}

std::unique_ptr<Controller> MakeController(const ControllerDesign& d, FirPrecision precision) {
  return FindVariant(d.variant).make(d, precision);
}

std::vector<std::string> VariantNames() {
  std::vector<std::string> names;
  for (const VariantDescriptor& v : Variants()) names.push_back(v.name);
  return names;
}

}  // namespace rcbench
