// A design's typed block set and its named view, swept over every variant and structure.
#include "variants/design_blocks.h"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/presets.h"
#include "variants/registry.h"
#include "variants/structure.h"

namespace rcbench {
namespace {

bool SameBlocks(const DesignBlocks& a, const DesignBlocks& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].tf.num != b[i].tf.num || a[i].tf.den != b[i].tf.den ||
        a[i].tf.delay != b[i].tf.delay)
      return false;
  return true;
}

TEST_CASE("every variant on every stage: its blocks are its structure's typed set, in field order",
          "[design_blocks]") {
  for (const VariantDescriptor& v : Variants())
    for (const std::string& stage : PlantPresetNames()) {
      CAPTURE(v.name, stage);
      const ControllerDesign d = v.design_from_stage(stage);
      const StructureDescriptor& s = FindStructure(v.structure);
      // The named view lists the structure's fields in order: every required one, and
      // the optional ones that are on.
      std::size_t next = 0;
      for (const BlockFieldInfo& f : s.block_fields) {
        if (next < d.blocks.size() && d.blocks[next].name == f.name) {
          ++next;
        } else {
          CHECK(f.optional);
        }
      }
      CHECK(next == d.blocks.size());
      // Its reader rebuilds the same typed set from the named view (design.json's path).
      const DesignBlocks back = s.blocks_from_named(d.blocks.named(), d.blocks.gains());
      CHECK(std::string(back.kind()) == d.blocks.kind());
      CHECK(SameBlocks(back, d.blocks));
      CHECK(back.gains() == d.blocks.gains());
    }
}

TEST_CASE("a block set's reader refuses unknown, repeated and missing blocks, naming them",
          "[design_blocks]") {
  const double ts = 1e-4;
  const TransferFunction one = TransferFunction::Gain(1.0, ts);
  const std::vector<NamedBlock> fig2 = {{"H1", one}, {"H2", one}, {"H3", one}};
  CHECK_NOTHROW(BlocksFromNamed<Fig2RcBlocks>(fig2));
  std::vector<NamedBlock> unknown = fig2;
  unknown.push_back({"Q", one});
  CHECK_THROWS_WITH(BlocksFromNamed<Fig2RcBlocks>(unknown),
                    Catch::Contains("block 'Q' is not one of the fig2-rc blocks (H1, H2, H3)"));
  std::vector<NamedBlock> twice = fig2;
  twice.push_back({"H2", one});
  CHECK_THROWS_WITH(BlocksFromNamed<Fig2RcBlocks>(twice),
                    Catch::Contains("block 'H2' is given twice"));
  const std::vector<NamedBlock> missing = {{"H1", one}, {"H3", one}};
  CHECK_THROWS_WITH(BlocksFromNamed<Fig2RcBlocks>(missing),
                    Catch::Contains("block 'H2' is missing"));
  // An optional block may be left out; a required one may not.
  const FeedbackBlocks pid = BlocksFromNamed<FeedbackBlocks>({{"PID", one}});
  CHECK_FALSE(pid.n.has_value());
  CHECK_THROWS_WITH(BlocksFromNamed<FeedbackBlocks>({{"N", one}}),
                    Catch::Contains("block 'PID' is missing") && Catch::Contains("N (optional)"));
}

TEST_CASE("DesignBlocks: As names both kinds, With keeps the kind", "[design_blocks]") {
  const double ts = 1e-4;
  const TransferFunction one = TransferFunction::Gain(1.0, ts);
  const DesignBlocks b = FeedbackBlocks{one, std::nullopt};
  CHECK(b.Is<FeedbackBlocks>());
  CHECK_FALSE(b.Is<PlugInRcBlocks>());
  CHECK_THROWS_WITH(b.As<PlugInRcBlocks>("StandardRcController"),
                    Catch::Equals("StandardRcController: the design holds feedback blocks, not "
                                  "plug-in blocks"));
  CHECK_THROWS_WITH(DesignBlocks().As<FeedbackBlocks>("x"), Catch::Contains("holds no blocks"));
  // With sets a block, adding an absent optional one in field order.
  const DesignBlocks notch = b.With("N", TransferFunction::Gain(2.0, ts));
  REQUIRE(notch.size() == 2);
  CHECK(notch[1].name == "N");
  CHECK(notch.As<FeedbackBlocks>("test").n->num == Poly{2.0});
  CHECK(b.size() == 1);  // the original is unchanged
  CHECK_THROWS_WITH(b.With("H1", one), Catch::Contains("block 'H1' is not one of the feedback"));
  CHECK(b.Find("PID") != nullptr);
  CHECK(b.Find("N") == nullptr);
}

}  // namespace
}  // namespace rcbench
