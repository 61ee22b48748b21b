#include "io/model_file.h"

#include <catch2/catch.hpp>

#include "io/input_error.h"

namespace rcbench {
namespace {

InputError ModelError(const std::string& text) {
  try {
    ModelFromJson(ParseJson(text, "m.json"), "m.json");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("expected InputError for: " << text);
  return InputError("", 0, "", "");
}

TEST_CASE("model file: round trip is exact", "[io][model]") {
  const TransferFunction g{{0.09535, 0.09526}, {1.0, -1.897, 0.9972}, 1, 1e-4};
  const TransferFunction h = ModelFromJson(ModelToJson(g), "rt.json");
  CHECK(h.num == g.num);
  CHECK(h.den == g.den);
  CHECK(h.delay == g.delay);
  CHECK(h.sample_period_s == g.sample_period_s);
}

TEST_CASE("model file: syntax errors give line and column", "[io][model]") {
  const InputError e = ModelError("{\n  \"num\": [1, 2,],\n  \"den\": [1]\n}\n");
  CHECK(e.file() == "m.json");
  CHECK(e.line() == 2);
  CHECK_THAT(e.what(), Catch::Contains("malformed JSON"));
  CHECK(ModelError("").line() == 1);
  CHECK_THAT(ModelError("{\"num\": [NaN]}").what(), Catch::Contains("malformed"));
  // A number that overflows a double is an input error, not a crash or exit 1.
  CHECK_THAT(ModelError("{\"sample_period_s\": 1e-4, \"num\": [1e999], \"den\": [1]}").what(),
             Catch::Contains("JSON"));
}

TEST_CASE("model file: each bad field is named", "[io][model]") {
  struct Case {
    std::string json, field;
  };
  const std::vector<Case> cases{
      {R"({"num": [1], "den": [1]})", "sample_period_s"},
      {R"({"sample_period_s": 0, "num": [1], "den": [1]})", "sample_period_s"},
      {R"({"sample_period_s": -1e-4, "num": [1], "den": [1]})", "sample_period_s"},
      {R"({"sample_period_s": "1e-4", "num": [1], "den": [1]})", "sample_period_s"},
      {R"({"sample_period_s": 1e-4, "den": [1]})", "num"},
      {R"({"sample_period_s": 1e-4, "num": [], "den": [1]})", "num"},
      {R"({"sample_period_s": 1e-4, "num": 1, "den": [1]})", "num"},
      {R"({"sample_period_s": 1e-4, "num": [1, "x"], "den": [1]})", "num[1]"},
      {R"({"sample_period_s": 1e-4, "num": [1, null], "den": [1]})", "num[1]"},
      {R"({"sample_period_s": 1e-4, "num": [1], "den": [0, 1]})", "den[0]"},
      // Coefficient ratios above kMaxCoefficientRatio (1e100) to den[0]; 1e100 itself passes.
      {R"({"sample_period_s": 1e-4, "num": [1, 1e308], "den": [1]})", "num[1]"},
      {R"({"sample_period_s": 1e-4, "num": [1e-300], "den": [1e-300, 1]})", "den[1]"},
      {R"({"sample_period_s": 1e-4, "num": [1.0000001e100], "den": [1]})", "num[0]"},
      {R"({"sample_period_s": 1e-4, "num": [1], "den": [1], "delay": 1.5})", "delay"},
      {R"({"sample_period_s": 1e-4, "num": [1], "den": [1], "delay": "2"})", "delay"},
      {R"({"sample_period_s": 1e-4, "num": [1], "den": [1], "delay": 10000000})", "delay"},
      {R"({"sample_period_s": 1e-4, "num": [1], "den": [1], "delay": 18446744073709551615})",
       "delay"},
      {R"({"sample_period_s": 1e-4, "num": [1], "den": [1], "delay": -9223372036854775808})",
       "delay"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.json);
    const InputError e = ModelError(c.json);
    CHECK(e.field() == c.field);
  }
  CHECK_THAT(ModelError("[1, 2]").what(), Catch::Contains("object"));
  CHECK(
      ModelFromJson(ParseJson(R"({"sample_period_s": 1e-4, "num": [1e100], "den": [1]})", "m"), "m")
          .num[0] == 1e100);
}

TEST_CASE("model file: JsonNumber states the range in readable form", "[io][model]") {
  const nlohmann::json j = {{"x", 5e-13}};
  try {
    JsonNumber(j, "x", "f.json", "blocks.Q", 1e-12, 1e6);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.field() == "blocks.Q.x");
    CHECK_THAT(e.what(), Catch::Contains("[1e-12, 1000000]") && Catch::Contains("5e-13"));
  }
}

TEST_CASE("model file: nested blocks name their path", "[io][model]") {
  const nlohmann::json j = ParseJson(R"({"blocks": {"H1": {"num": [1], "den": []}}})", "d.json");
  try {
    ModelFromJson(j.at("blocks").at("H1"), "d.json", "blocks.H1");
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(e.field() == "blocks.H1.den");
  }
}

}  // namespace
}  // namespace rcbench
