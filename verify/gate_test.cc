#include "verify/gate.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <set>

#include "io/input_error.h"
#include "plant/presets.h"
#include "variants/presets.h"
#include "verify/claims.h"
#include "verify/papers.h"

namespace rcbench {
namespace {

TEST_CASE("gates: bounds, missing results, non-finite values") {
  ResultSet r;
  r.results = {{"a/e_rms_pct", 0.2, ""}, {"b/stable", 1.0, ""}, {"c/x", NAN, ""}};
  const auto gates = ParseGates(R"(
[[gate]]
id = "a/e_rms_pct"
max = 0.25
reason = "test"
[[gate]]
id = "b/stable"
min = 1
reason = "test"
[[gate]]
id = "c/x"
max = 1e9
reason = "nan fails"
[[gate]]
id = "d/missing"
min = 0
max = 1
reason = "missing fails"
)",
                                "t.toml");
  REQUIRE(gates.size() == 4);
  GateReport g = EvaluateGates(r, gates);
  CHECK(g.rows[0].pass);
  CHECK(g.rows[1].pass);
  CHECK_FALSE(g.rows[2].pass);
  CHECK_FALSE(g.rows[3].pass);
  CHECK(g.violations == 2);
  r.results[0].value = 0.26;
  CHECK_FALSE(EvaluateGates(r, gates).rows[0].pass);
  const std::string table = FormatGateTable(g);
  CHECK(table.find("FAIL") != std::string::npos);
  CHECK(table.find("2 violated") != std::string::npos);
}

TEST_CASE("gates: an expected failure counts only when it passes or is missing") {
  const auto gates = ParseGates(R"(
[[gate]]
id = "claim/ordering"
max = 1
expected_failure = true
reason = "the paper's ordering does not hold under this noise model"
[[gate]]
id = "claim/other"
max = 1
expected_failure = true
reason = "known miss"
[[gate]]
id = "claim/absent"
max = 1
expected_failure = true
reason = "known miss"
)",
                                "t.toml");
  REQUIRE(gates.size() == 3);
  CHECK(gates[0].expected_failure);
  ResultSet r;
  r.results = {{"claim/ordering", 1.2, ""}, {"claim/other", 0.5, ""}};
  const GateReport g = EvaluateGates(r, gates);
  CHECK(g.expected_failures == 1);  // 1.2 misses max = 1, as expected
  CHECK(g.violations == 2);         // 0.5 passes unexpectedly; the third is missing
  const std::string table = FormatGateTable(g);
  CHECK(table.find("expected failure") != std::string::npos);
  CHECK(table.find("unexpected pass") != std::string::npos);
  CHECK(table.find("1 expected failures, 2 violated") != std::string::npos);
  CHECK_THROWS_AS(ParseGates("[[gate]]\nid = \"x\"\nmax = 1\nexpected_failure = 1\nreason = "
                             "\"r\"\n",
                             "t.toml"),
                  InputError);  // a boolean, not a number
}

TEST_CASE("gates file errors name the field") {
  CHECK_THROWS_AS(ParseGates("[[gate]]\nid = \"x\"\nreason = \"r\"\n", "t.toml"),
                  InputError);  // no bound
  CHECK_THROWS_AS(ParseGates("[[gate]]\nid = \"x\"\nmax = 1\n", "t.toml"),
                  InputError);  // no reason
  CHECK_THROWS_AS(ParseGates("[[gate]]\nid = \"x\"\nmax = 1\nmin = 2\nreason = \"r\"\n", "t.toml"),
                  InputError);
  CHECK_THROWS_AS(ParseGates("[[gate]]\nid = \"x\"\nmaxx = 1\nreason = \"r\"\n", "t.toml"),
                  InputError);
  CHECK_THROWS_AS(ParseGates("[[gate]\n", "t.toml"), InputError);
}

// The InputError's line for a gates text, or -1 if it parses.
int ErrorLine(const std::string& text) {
  try {
    ParseGates(text, "t.toml");
  } catch (const InputError& e) {
    return e.line();
  }
  return -1;
}

TEST_CASE("gates: bounds must be finite and exact, ids unique, errors at the key's line") {
  const std::string head = "[[gate]]\nid = \"x\"\nreason = \"r\"\n";
  // 2^53 + 1 must not read as 0 (toml++ refuses the inexact conversion, so the optional is
  // empty and must not be dereferenced).
  CHECK(ErrorLine(head + "max = 9007199254740993\n") == 4);
  CHECK(ErrorLine(head + "min = -9007199254740993\n") == 4);
  const auto exact = ParseGates(head + "max = 9007199254740992\n", "t.toml");
  REQUIRE(exact.size() == 1);
  CHECK(*exact[0].max == 9007199254740992.0);
  CHECK(*ParseGates(head + "max = 1e300\n", "t.toml")[0].max == 1e300);
  // inf made a gate that cannot fail; nan made one that always fails with exit 1.
  CHECK(ErrorLine(head + "max = inf\n") == 4);
  CHECK(ErrorLine(head + "min = -inf\n") == 4);
  CHECK(ErrorLine(head + "min = nan\n") == 4);
  CHECK(ErrorLine(head + "max = 1\nmin = nan\n") == 5);
  try {
    ParseGates(head + "max = nan\n", "t.toml");
    FAIL("nan accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "gate[0].max");
    CHECK(std::string(e.what()).find("finite") != std::string::npos);
  }
  // A duplicate id: the second definition's id line, naming the first.
  const std::string dup = head + "max = 1\n[[gate]]\nid = \"x\"\nmax = 2\nreason = \"r\"\n";
  CHECK(ErrorLine(dup) == 6);
  try {
    ParseGates(dup, "t.toml");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("line 2") != std::string::npos);
  }
  CHECK(ErrorLine(head + "max = 1\n[[gate]]\nid = \"y\"\nmax = 2\nreason = \"r\"\n") == -1);
}

TEST_CASE("results round-trip, with null for non-finite values") {
  ResultSet r;
  r.results = {{"a", 1.5, "note"}, {"b", INFINITY, ""}};
  const ResultSet back = ResultsFromJson(ResultsToJson(r), "mem");
  REQUIRE(back.results.size() == 2);
  CHECK(back.results[0].value == 1.5);
  CHECK(back.results[0].note == "note");
  CHECK(std::isnan(back.results[1].value));
  CHECK_THROWS_AS(ResultsFromJson(nlohmann::json::parse(R"({"results": [{"id": "a"}]})"), "f"),
                  InputError);
  CHECK_THROWS_AS(
      ResultsFromJson(nlohmann::json::parse(
                          R"({"results": [{"id": "a", "value": 1}, {"id": "a", "value": 2}]})"),
                      "f"),
      InputError);
}

// The field an InputError names for a results.json text, or "(accepted)".
std::string RefusedResultsField(const std::string& text) {
  try {
    ResultsFromJson(nlohmann::json::parse(text), "r.json");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("r.json"));
    return e.field();
  }
  return "(accepted)";
}

TEST_CASE("results: keys the writer does not write are refused, naming file and key") {
  // An extra key in an entry or at the top level is refused, not ignored.
  CHECK(RefusedResultsField(R"({"results": [{"id": "a", "value": 1, "extra": 3}]})") ==
        "results[0].extra");
  CHECK(RefusedResultsField(R"({"results": [{"id": "a", "value": 1}], "junk": 1})") == "junk");
  CHECK(RefusedResultsField(R"({"results": [{"id": "a", "value": 1, "note": 2}]})") ==
        "results[0].note");
  CHECK(
      RefusedResultsField(
          R"({"schema": "rcbench-results/1", "results": [{"id": "a", "value": 1, "note": "n"}]})") ==
      "(accepted)");
  // Everything ResultsToJson writes (verify --all --out, the report's results.json) reads back.
  ResultSet r;
  r.results = {{"a", 1.5, "why"}, {"b", NAN, ""}, {"c", -2.0, ""}};
  CHECK(RefusedResultsField(ResultsToJson(r).dump(1)) == "(accepted)");
}

TEST_CASE("the committed gates file covers every variant, stage, reference and claim") {
  const auto gates = ReadGateFiles({std::string(RCBENCH_SOURCE_DIR) + "/verify/gates.toml",
                                    std::string(RCBENCH_SOURCE_DIR) + "/verify/regression.toml"});
  std::multiset<std::string> ids;
  for (const Gate& g : gates) {
    CAPTURE(g.id);
    CHECK(g.reason.size() > 10);  // a sentence, not a word
    ids.insert(g.id);
  }
  auto gated = [&](const std::string& id) {
    CAPTURE(id);
    CHECK(ids.count(id) >= 1);
  };
  for (const std::string& v : VariantNames()) {
    for (const std::string& stage : PlantPresetNames()) {
      gated(stage + "/" + v + "/stable");
      gated(stage + "/" + v + "/unstable_poles");
      // parallel-rc's small gain, its DC mode removed, is a real condition on every stage.
      if (DesignFromPreset(v, stage).structure == "parallel-rc")
        gated(stage + "/" + v + "/small-gain");
    }
    const std::string own = OwnPreset(v);
    for (const std::string& r : PaperReferences(own))
      for (const char* cond : {"ideal", "sensor"})
        for (const char* m : {"e_rms_pct", "e_max_pct"})
          gated(own + "/" + v + "/" + r + "/" + cond + "/" + m);
    for (const std::string& r : PaperReferences(own))
      gated(own + "/" + v + "/" + r + "/sensor/e_rms_over_floor");
  }
  // Every claim is gated: on holding, or, where it does not hold, on its value.
  for (const ClaimConditions& cond : {IdealConditions(), SensorConditions(Paper000().stage)}) {
    ClaimOptions o;
    o.conditions = cond;
    for (const ClaimCheck& c : CheckPaperClaims(o)) {
      CAPTURE(c.id);
      CHECK(ids.count("claim/" + c.id + "/holds") + ids.count("claim/" + c.id) >= 1);
    }
  }
}

TEST_CASE(
    "the gates compiled in are verify/gates.toml's, and name each expected failure's reason") {
  const std::vector<Gate> file = ReadGates(std::string(RCBENCH_SOURCE_DIR) + "/verify/gates.toml");
  const std::vector<Gate>& built = HandWrittenGates();
  REQUIRE(built.size() == file.size());
  int expected_failures = 0;
  for (std::size_t i = 0; i < file.size(); ++i) {
    CAPTURE(file[i].id);
    CHECK(built[i].id == file[i].id);
    CHECK(built[i].reason == file[i].reason);
    CHECK(built[i].expected_failure == file[i].expected_failure);
    if (!file[i].expected_failure) continue;
    ++expected_failures;
    // Found from the claim's id, whether the gate is on its value or on "/holds".
    std::string claim = file[i].id;
    if (claim.size() > 6 && claim.compare(claim.size() - 6, 6, "/holds") == 0)
      claim.resize(claim.size() - 6);
    CHECK(ExpectedFailureReason(file, claim) == file[i].reason);
  }
  CHECK(expected_failures > 0);
  // A claim without an expected-failure gate has no reason, even where it is gated.
  CHECK(
      ExpectedFailureReason(file, "claim/paper000/table1/ideal/fir-inverse-rc/e_rms_pct").empty());
  CHECK(ExpectedFailureReason(file, "claim/no/such/claim").empty());
}

}  // namespace
}  // namespace rcbench
