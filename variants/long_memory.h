// The variants with long FIR memories (MemoryFir), designed at any period N: how a
// memory's cost and form (direct or partitioned, variants/block_runtime.h) scale with N.
// Shared by the long-memory tests and bench/long_memory_bench.cc.
//   for (const std::string& v : FirMemoryVariants())
//     ControllerDesign d = DesignFirMemoryVariantAtPeriod(v, 65536);
#pragma once

#include <string>
#include <vector>

#include "plant/presets.h"
#include "variants/controller.h"

namespace rcbench {

// The stage the study designs on: paper 000's, at 10 kHz.
inline constexpr const char* kLongMemoryStage = kPaperFirInversionStage;

// The registered variants with a design_at_period (variants/registry.h): noncausal-fir-rc
// (H: 2N - 1 taps), zpetc-rc (H1: 2(N - d - s) + 1 taps), fir-inverse-rc (H1: N + 1 or
// N + 2 taps, H3: N taps).
const std::vector<std::string>& FirMemoryVariants();

// `variant` designed at period_samples N on kLongMemoryStage by its descriptor's
// design_at_period: noncausal-fir-rc with that stage's preset spec and its full L = 2N - 1;
// zpetc-rc from the stage's identification at its own N (the fitted model does not depend
// on N); fir-inverse-rc from the stage's identification experiment run at M = N (its ETFE
// grid is the period). Throws std::invalid_argument for another variant or an N the
// variant's design refuses.
ControllerDesign DesignFirMemoryVariantAtPeriod(const std::string& variant, int period_samples);

// The taps of every long FIR memory of a design (fig2-rc: H1 and H3's numerator;
// parallel-rc: H), summed: the direct form's multiply-adds per sample.
std::size_t FirMemoryTaps(const ControllerDesign& d);

}  // namespace rcbench
