// Stages that depend on the controllers and the verification harness. Until those
// libraries are part of the build, each shows a visible "not available" note.
#include "reports/context.h"

namespace rcbench {

void StageDesigns(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("designs", "Controller designs");
  ctx.Unavailable(s, "controller designs (variants/)");
}

void StageTracking(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("tracking", "Tracking");
  ctx.Unavailable(s, "closed-loop tracking (verify/)");
}

void StageRobustness(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("robustness", "Robustness");
  ctx.Unavailable(s, "robustness sweep (verify/)");
}

void StageCost(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("cost", "Per-sample cost");
  ctx.Unavailable(s, "per-sample cost (variants/)");
}

void StageMeasuredData(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("data", "Measured data");
  ctx.Unavailable(s, "measured-data pipeline");
}

void StageReproducibility(ReportContext& ctx) {
  Section& s = ctx.doc().AddSection("method", "Configuration and reproducibility");
  const ReportConfig& c = ctx.config();
  s.paragraphs.push_back("Seed " + std::to_string(c.seed) + ".");
}

}  // namespace rcbench
