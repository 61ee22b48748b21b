#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "plant/presets.h"
#include "reports/context.h"
#include "reports/test_fixture.h"
#include "variants/presets.h"
#include "verify/loop.h"

namespace rcbench {
namespace {

// Data rows of a figure CSV (header and '#' lines excluded); ReadCsv refuses an empty one.
int DataRows(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  int rows = -1;  // the header
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++rows;
  return rows;
}

double Result(const ReportContext& ctx, const std::string& id) {
  const ResultValue* v = ctx.Find(id);
  REQUIRE(v != nullptr);
  return v->value;
}

TEST_CASE("model robustness stage: a table, two maps and ids per design", "[model_robustness]") {
  ReportConfig c = testing::ReducedConfig();  // 2 x 2 resonance grid, 8 periods
  const std::string dir =
      testing::TestOutputRoot() + "/model-robustness-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  ReportContext ctx(c, dir);
  const std::string stage = "paper-noncausal-fir";
  const std::vector<ControllerDesign> designs = {DesignFromPreset("pid-notch", stage),
                                                 DesignFromPreset("noncausal-fir-rc", stage)};
  const TransferFunction model = PlantModelFromSpec(GetPlantPreset(stage).spec).tf;
  StageModelRobustness(ctx, designs, model, "the stage's model");
  REQUIRE(ctx.figures().size() == 2);
  const int resonance_points = c.sweep_points * c.sweep_points, gain_delay_points = 5 * 4;
  for (const ControllerDesign& d : designs) {
    CAPTURE(d.variant);
    const std::string id = "report/data/" + d.variant + "/robust/";
    const double rs = Result(ctx, id + "resonance/stable_points");
    const double gs = Result(ctx, id + "gain_delay/stable_points");
    CHECK(rs >= 0);
    CHECK(rs <= resonance_points);
    // The nominal model (gain x1, no extra delay) is in the gain x delay grid, and each
    // preset design is stable on its own stage.
    CHECK(gs >= 1);
    CHECK(gs <= gain_delay_points);
    // Every point of each grid is on its map, as a stable square or an unstable cross, and
    // the stable ones are the counted ones.
    for (const auto& [grid, points, stable] :
         {std::tuple{"resonance", resonance_points, rs}, {"gain-delay", gain_delay_points, gs}}) {
      const std::string stem = dir + "/fig-model-robust-" + grid + "-" + d.variant;
      const int s = DataRows(stem + "-stable.csv"), u = DataRows(stem + "-unstable.csv");
      CHECK(s + u == points);
      CHECK(static_cast<double>(s) == stable);
    }
  }
  // 3 extra samples of delay destabilise the repetitive controller's loop somewhere on the
  // grid (its phase lead is matched to the stage's own delay): the map shows a boundary.
  CHECK(Result(ctx, "report/data/noncausal-fir-rc/robust/gain_delay/stable_points") <
        gain_delay_points);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rcbench
