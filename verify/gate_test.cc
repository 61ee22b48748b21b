#include "verify/gate.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "io/input_error.h"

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

TEST_CASE("the committed gates file parses and every gate has a reason") {
  const auto gates = ReadGates(std::string(RCBENCH_SOURCE_DIR) + "/verify/gates.toml");
  CHECK(gates.size() >= 20);
}

}  // namespace
}  // namespace rcbench
