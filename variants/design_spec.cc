#include "variants/design_spec.h"

namespace rcbench {

void DesignSpec::Refuse(const std::string& what) { throw std::invalid_argument(what); }

std::vector<std::string> SpecSchema::SpecKeys() const {
  std::vector<std::string> out;
  for (const SpecFieldInfo& f : fields) out.push_back(f.range.key);
  return out;
}

std::vector<std::string> SpecSchema::GainKeys() const {
  std::vector<std::string> out;
  for (const SpecFieldInfo& f : fields)
    if (f.gain) out.push_back(f.gain);
  return out;
}

}  // namespace rcbench
