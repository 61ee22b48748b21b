// Run-time choice of the instruction set for hot kernels (AVX-512, AVX2+FMA, scalar), so
// one portable build runs at speed everywhere. RCBENCH_ISA=scalar|avx2|avx512 in the
// environment can lower the choice (never raise it above what the CPU has).
//   Isa isa = ActiveIsa();            // e.g. Isa::kAvx512 on this machine
//   if (IsaSupported(Isa::kAvx2)) ...
#pragma once

#include <string_view>

namespace rcbench {

enum class Isa { kScalar = 0, kAvx2 = 1, kAvx512 = 2 };

// "scalar", "avx2", "avx512".
const char* IsaName(Isa isa) noexcept;
// Throws std::invalid_argument naming the value and the allowed names.
Isa ParseIsa(std::string_view name);
// True if this CPU (and OS) can run kernels compiled for `isa`.
bool IsaSupported(Isa isa) noexcept;
// The best supported ISA, lowered by RCBENCH_ISA if set (an unknown or unsupported value
// is ignored). Computed once.
Isa ActiveIsa() noexcept;

}  // namespace rcbench
