#include "variants/block_runtime.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/simd_dispatch.h"

namespace rcbench {

BlockFilter::BlockFilter(const TransferFunction& g_in) {
  g_in.Validate();
  TransferFunction g = g_in.Normalized();
  g.num = PolyTrim(g.num);
  g.den = PolyTrim(g.den);
  // Leading zeros of the numerator are delay.
  std::size_t lead = 0;
  while (lead + 1 < g.num.size() && g.num[lead] == 0.0) ++lead;
  const int delay = g.delay + static_cast<int>(lead);
  if (delay < 0) {
    std::ostringstream os;
    os << "BlockFilter: total delay " << delay
       << " < 0 (a lead) cannot be realised by a block; allowed: >= 0";
    throw std::invalid_argument(os.str());
  }
  const Poly num(g.num.begin() + static_cast<long>(lead), g.num.end());
  if (g.den.size() == 1) {
    if (num.size() == 1) {
      gain_ = num[0];
      kind_ = delay == 0 ? Kind::kGain : Kind::kDelay;
      if (delay > 0) {
        delay_.emplace(static_cast<std::size_t>(delay));
        state_bytes_ = 2 * (static_cast<std::size_t>(delay) + 1) * sizeof(double);
      }
    } else {
      kind_ = Kind::kFir;
      fir_.emplace(num);
      state_bytes_ = fir_->state_bytes();
      if (delay > 0) {
        delay_.emplace(static_cast<std::size_t>(delay));
        state_bytes_ += 2 * (static_cast<std::size_t>(delay) + 1) * sizeof(double);
      }
    }
  } else {
    kind_ = Kind::kIir;
    SosDesign sos = SosFromTransferFunction(g);
    const std::size_t sections = sos.sections.size();
    const std::size_t sos_delay = static_cast<std::size_t>(std::max(sos.delay, 0));
    sos_.emplace(std::move(sos));
    state_bytes_ = sections * 2 * sizeof(double) + 2 * (sos_delay + 1) * sizeof(double);
  }
}

double BlockFilter::Step(double x) noexcept {
  switch (kind_) {
    case Kind::kGain:
      return gain_ * x;
    case Kind::kDelay:
      return gain_ * delay_->Step(x);
    case Kind::kFir: {
      const double y = fir_->Step(x);
      return delay_ ? delay_->Step(y) : y;
    }
    case Kind::kIir:
      return sos_->Step(x);
  }
  return 0.0;
}

void BlockFilter::Reset() noexcept {
  if (delay_) delay_->Reset();
  if (fir_) fir_->Reset();
  if (sos_) sos_->Reset();
}

const char* MemoryFormName(MemoryForm form) noexcept {
  switch (form) {
    case MemoryForm::kAuto:
      return "auto";
    case MemoryForm::kDirect:
      return "direct";
    case MemoryForm::kPartitioned:
      return "partitioned";
  }
  return "?";
}

namespace {

thread_local MemoryForm forced_form = MemoryForm::kAuto;

// Crossovers of one CPU family: the first length of BM_MemoryCrossover's sweep (256, 512,
// 768, 1024, 1536, 2048, ... taps) at which MemoryFir's partitioned form (default blocks)
// read faster than its direct form, mean ns per Step() in interleaved batches, one process
// pinned to one vCPU (bench/long_memory_bench.cc; docs/performance.md, "Long memories").
struct Crossover {
  std::size_t plain, folded, single;  // double taps, exactly symmetric double taps, float
};
// AMD Zen 5 (EPYC family 26), AVX-512 kernels, two runs: double 512 taps 1.14 / 1.04,
// 768 0.84 / 0.78; symmetric (folded) 1024 1.00 / 0.96, 1536 0.72 / 0.71; float 1024
// 1.11 / 1.05, 1536 0.92 / 0.88 (partitioned / direct).
constexpr Crossover kZen5Avx512{768, 1536, 1536};
// The AVX2 kernels (RCBENCH_ISA=avx2) on the same Zen 5, one run (the partitioned
// filter's clones stay AVX-512 there): double 256 taps 1.07, 512 0.70; float 512 1.17,
// 768 0.92. The AVX2 path does not fold symmetric taps.
constexpr Crossover kAvx2{512, 512, 768};

}  // namespace

std::size_t MemoryCrossoverTaps(FirPrecision precision, bool symmetric_taps) noexcept {
  // The direct kernels follow the dispatch (RCBENCH_ISA can lower it); the scalar kernels
  // are slower still, so the AVX2 figures are an upper bound for them.
  const Crossover& c = ActiveIsa() == Isa::kAvx512 ? kZen5Avx512 : kAvx2;
  if (precision == FirPrecision::kFloat) return c.single;
  return symmetric_taps ? c.folded : c.plain;
}

MemoryForm ResolveMemoryForm(std::span<const double> taps, FirPrecision precision,
                             MemoryForm form) noexcept {
  if (form == MemoryForm::kAuto) form = forced_form;
  if (form != MemoryForm::kAuto) return form;
  const bool symmetric =
      taps.size() >= AlignedFir::kFoldMinTaps && AlignedFir::IsExactlySymmetric(taps);
  return taps.size() >= MemoryCrossoverTaps(precision, symmetric) ? MemoryForm::kPartitioned
                                                                  : MemoryForm::kDirect;
}

ScopedMemoryForm::ScopedMemoryForm(MemoryForm form) noexcept : previous_(forced_form) {
  forced_form = form;
}
ScopedMemoryForm::~ScopedMemoryForm() { forced_form = previous_; }

MemoryFir::MemoryFir(std::span<const double> taps, FirPrecision precision, std::size_t phase_copies,
                     MemoryForm form) {
  if (ResolveMemoryForm(taps, precision, form) == MemoryForm::kPartitioned) {
    if (precision == FirPrecision::kFloat) {
      // The float path's values: taps and samples rounded to float, as FloatFirFilter
      // stores them (it throws for taps beyond float; so does this).
      const FloatFirFilter check(taps);
      std::vector<double> rounded(taps.begin(), taps.end());
      for (double& t : rounded) t = static_cast<double>(static_cast<float>(t));
      partitioned_ = std::make_unique<PartitionedFirFilter>(rounded);
      round_input_ = true;
    } else {
      partitioned_ = std::make_unique<PartitionedFirFilter>(taps);
    }
  } else if (precision == FirPrecision::kFloat) {
    single_.emplace(taps);
  } else {
    double_.emplace(taps, phase_copies);
  }
}

void MemoryFir::Reset() noexcept {
  out_ = 0.0;
  if (partitioned_) partitioned_->Reset();
  if (single_) single_->Reset();
  if (double_) double_->Reset();
}

std::size_t MemoryFir::state_bytes() const noexcept {
  if (partitioned_) return partitioned_->state_bytes() + sizeof(double);
  return single_ ? single_->state_bytes() : double_->state_bytes();
}

void CheckFiniteTaps(const std::vector<double>& taps, const std::string& what) {
  for (std::size_t k = 0; k < taps.size(); ++k)
    if (!std::isfinite(taps[k])) {
      std::ostringstream os;
      os << what << ": tap " << k << " is " << taps[k]
         << " (a coefficient over den[0] overflows); allowed: finite taps";
      throw std::invalid_argument(os.str());
    }
}

ActuatorLimits ActuatorLimits::Checked(double u_min_v, double u_max_v) {
  if (!(u_min_v < u_max_v)) {
    std::ostringstream os;
    os << "actuator limits u_min_v = " << u_min_v << ", u_max_v = " << u_max_v
       << ": need u_min_v < u_max_v";
    throw std::invalid_argument(os.str());
  }
  return {u_min_v, u_max_v};
}

ActuatorLimits ActuatorLimits::FromDesign(const ControllerDesign& d) {
  return ActuatorLimits::Checked(d.limits.u_min_v, d.limits.u_max_v);
}

void SetActuatorLimits(ControllerDesign& d, double u_min_v, double u_max_v) {
  d.limits = ActuatorLimits::Checked(u_min_v, u_max_v);
}

}  // namespace rcbench
