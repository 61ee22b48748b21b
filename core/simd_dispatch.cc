#include "core/simd_dispatch.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace rcbench {

const char* IsaName(Isa isa) noexcept {
  switch (isa) {
    case Isa::kAvx512:
      return "avx512";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kScalar:
      break;
  }
  return "scalar";
}

Isa ParseIsa(std::string_view name) {
  if (name == "scalar") return Isa::kScalar;
  if (name == "avx2") return Isa::kAvx2;
  if (name == "avx512") return Isa::kAvx512;
  throw std::invalid_argument("ISA '" + std::string(name) +
                              "' is not one of: scalar, avx2, avx512");
}

bool IsaSupported(Isa isa) noexcept {
  __builtin_cpu_init();
  switch (isa) {
    case Isa::kAvx512:
      // The kernels use F (and DQ for float reductions); BW/VL are not needed.
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::kScalar:
      return true;
  }
  return false;
}

namespace {

Isa DetectIsa() noexcept {
  Isa best = IsaSupported(Isa::kAvx512) ? Isa::kAvx512
             : IsaSupported(Isa::kAvx2) ? Isa::kAvx2
                                        : Isa::kScalar;
  if (const char* env = std::getenv("RCBENCH_ISA")) {
    try {
      const Isa wanted = ParseIsa(env);
      if (static_cast<int>(wanted) < static_cast<int>(best)) best = wanted;
    } catch (const std::invalid_argument&) {
      // Unknown names are ignored: the environment must not break a controller.
    }
  }
  return best;
}

}  // namespace

Isa ActiveIsa() noexcept {
  static const Isa isa = DetectIsa();
  return isa;
}

}  // namespace rcbench
