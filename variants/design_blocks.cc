#include "variants/design_blocks.h"

namespace rcbench {
namespace blocks_detail {

void Refuse(const std::string& what) { throw std::invalid_argument(what); }
void Refuse(const std::string& field, const std::string& what) { throw BlockSetError(field, what); }

std::string Names(const std::vector<BlockFieldInfo>& fields) {
  std::string out;
  for (const BlockFieldInfo& f : fields)
    out += (out.empty() ? "" : ", ") + f.name + (f.optional ? " (optional)" : "");
  return out;
}

}  // namespace blocks_detail

const TransferFunction* DesignBlocks::Find(const std::string& name) const {
  for (const NamedBlock& b : named_)
    if (b.name == name) return &b.tf;
  return nullptr;
}

DesignBlocks DesignBlocks::With(const std::string& name, const TransferFunction& tf) const {
  if (!from_named_) blocks_detail::Refuse("a design with no blocks has no block '" + name + "'");
  std::vector<NamedBlock> named = named_;
  bool found = false;
  for (NamedBlock& b : named)
    if (b.name == name) b.tf = tf, found = true;
  if (!found) named.push_back({name, tf});
  return from_named_(named, gains_);
}

DesignBlocks DesignBlocks::WithGain(const std::string& name, double value) const {
  if (!gains_.count(name))
    blocks_detail::Refuse(std::string("gain '") + name + "' is not a gain of the " + kind_);
  BlockGainValues gains = gains_;
  gains[name] = value;
  return from_named_(named_, gains);
}

}  // namespace rcbench
