// The structure registry's typed parts, swept over every registered structure.
#include "variants/structure.h"

#include <catch2/catch.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "variants/registry.h"

namespace rcbench {
namespace {

// A design of `structure`: the first registered variant on it, on its own stage.
ControllerDesign DesignOf(const std::string& structure) {
  for (const VariantDescriptor& v : Variants())
    if (v.structure == structure) return v.design_from_stage(v.own_stage);
  throw std::invalid_argument("no variant on structure " + structure);
}

// The message of `f`'s std::invalid_argument; empty if it throws none.
template <class F>
std::string RefusalOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Parts of test structures (named: the erased descriptor keeps them beyond this file).
namespace structure_test {

template <class T>
struct DuplicateParts {
  T a, b;
  static constexpr auto Fields() {
    return std::tuple{Part("A", &DuplicateParts::a), Part("A", &DuplicateParts::b)};
  }
};

template <class T>
struct GainParts {
  T h;
  double k_gain = 1.0;
  static constexpr auto Fields() {
    return std::tuple{Part("H", &GainParts::h), Part("K", &GainParts::k_gain)};
  }
};

// The block set of the test structures: one block H.
struct OneBlock {
  TransferFunction h;
  static constexpr const char* kKind = "test blocks";
  static constexpr auto Fields() { return std::array{RequiredBlock("H", &OneBlock::h)}; }
};

}  // namespace structure_test

using structure_test::DuplicateParts;
using structure_test::GainParts;

TEST_CASE("every structure's parts: unique field names, side conditions on existing fields",
          "[structure]") {
  REQUIRE_FALSE(Structures().empty());
  for (const StructureDescriptor& s : Structures()) {
    CAPTURE(s.name);
    std::set<std::string> names, transfer_functions;
    for (const PartFieldInfo& f : s.part_fields) {
      CHECK(names.insert(f.name).second);
      if (f.transfer_function) transfer_functions.insert(f.name);
    }
    for (const SideCondition& c : s.side_conditions)
      for (const std::string& part : c.parts) {
        CAPTURE(c.name, part);
        CHECK(transfer_functions.count(part) == 1);
      }
    // The named view is the transfer-function fields, in declaration order.
    const StructureParts p = s.parts(DesignOf(s.name));
    CHECK(p.structure() == s.name);
    std::vector<std::string> view, declared;
    for (const auto& [name, tf] : p.named()) view.push_back(name);
    for (const PartFieldInfo& f : s.part_fields)
      if (f.transfer_function) declared.push_back(f.name);
    CHECK(view == declared);
  }
}

TEST_CASE("a structure refuses the parts of another structure, naming both", "[structure]") {
  for (const StructureDescriptor& from : Structures()) {
    const ControllerDesign d = DesignOf(from.name);
    const StructureParts p = from.parts(d);
    for (const StructureDescriptor& to : Structures()) {
      if (to.name == from.name) continue;
      CAPTURE(from.name, to.name);
      const std::string both =
          "the parts of structure " + from.name + " were handed to structure " + to.name;
      LoopWiring w;
      CHECK(RefusalOf([&] { to.wire(d, p, w); }) == both);
      CHECK(RefusalOf([&] { to.law(p); }) == both);
      if (to.memory) CHECK(RefusalOf([&] { to.memory(p); }) == both);
      for (const SmallGainCondition& c : to.conditions)
        CHECK(RefusalOf([&] { c.bind(p); }) == both);
    }
  }
}

TEST_CASE("parallel-rc's gain K is in its block set: the parts read it, its reader needs it",
          "[structure]") {
  ControllerDesign d = DesignOf(kParallelRcStructure);
  const StructureDescriptor& s = FindStructure(kParallelRcStructure);
  CHECK(s.block_gains == std::vector<std::string>{"K"});
  REQUIRE(d.blocks.gains().count("K") == 1);
  CHECK(d.spec.gains().count("K") == 0);  // one place: the block set
  const double k = d.blocks.As<ParallelRcBlocks>("test").k_gain;
  CHECK(s.parts(d).As<ParallelRcParts>(kParallelRcStructure)->k_gain == k);
  d.blocks = d.blocks.WithGain("K", 2 * k);
  CHECK(s.parts(d).As<ParallelRcParts>(kParallelRcStructure)->k_gain == 2 * k);
  CHECK(RefusalOf([&] { s.blocks_from_named(d.blocks.named(), {}); }) ==
        "gain 'K' is missing (the parallel-rc blocks hold it)");
  CHECK_THROWS_WITH(d.blocks.WithGain("L", 1.0),
                    Catch::Contains("gain 'L' is not a gain of the parallel-rc blocks"));
}

TEST_CASE("MakeStructure refuses repeated part names and side conditions on unknown parts",
          "[structure]") {
  TypedStructure<DuplicateParts, structure_test::OneBlock> dup;
  dup.name = "dup";
  CHECK_THROWS_WITH(MakeStructure(dup), Catch::Contains("structure dup: part 'A'"));
  TypedStructure<GainParts, structure_test::OneBlock> gain;
  gain.name = "gain";
  gain.side_conditions = {{"X-stable", SideCondition::Kind::kPolesOfParts, {"X"}, ""}};
  CHECK_THROWS_WITH(MakeStructure(gain), Catch::Contains("side condition X-stable names 'X'"));
  // A scalar gain has no poles.
  gain.side_conditions = {{"K-stable", SideCondition::Kind::kPolesOfParts, {"K"}, ""}};
  CHECK_THROWS_WITH(MakeStructure(gain), Catch::Contains("side condition K-stable names 'K'"));
  gain.side_conditions = {{"H-stable", SideCondition::Kind::kPolesOfParts, {"H"}, ""}};
  CHECK(MakeStructure(gain).part_fields.size() == 2);
}

TEST_CASE("a bound small-gain condition reads the typed parts and their scalar gains",
          "[structure]") {
  TypedStructure<GainParts, structure_test::OneBlock> s;
  s.name = "gain";
  s.parts = [](const ControllerDesign&) -> GainParts<TransferFunction> {
    return {TransferFunction::Gain(2.0, 1e-4), 3.0};
  };
  s.conditions = {
      {"h-k", [](Complex g, const GainParts<Complex>& v) { return v.h * v.k_gain * g; }, ""}};
  const StructureDescriptor d = MakeStructure(s);
  const StructureParts p = d.parts(ControllerDesign{});
  REQUIRE(p.named().size() == 1);
  CHECK(p.Get("H").num == Poly{2.0});
  CHECK_THROWS_WITH(p.Get("K"), Catch::Contains("structure gain has no part 'K'"));
  const PartsFunction f = d.conditions[0].bind(p);
  CHECK(f(0.5, PartResponsesAt(p, 0.1)) == Complex(3.0));
  const std::vector<Complex> none;
  CHECK_THROWS_AS(f(0.5, none), std::invalid_argument);
}

}  // namespace rcbench
