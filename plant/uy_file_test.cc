#include "plant/uy_file.h"

#include <catch2/catch.hpp>
#include <string>

#include "io/input_error.h"

namespace rcbench {
namespace {

// "# sample_rate_hz = F", the header and `rows` rows of u,y (line of row i: i + 3).
std::string Uy(int rows, const std::string& meta = "# sample_rate_hz = 10000\n") {
  std::string s = meta + "u,y\n";
  for (int i = 0; i < rows; ++i) s += std::to_string(i % 4) + "," + std::to_string(i % 3) + "\n";
  return s;
}

std::string ErrorOf(const std::string& text, const UyReadOptions& o) {
  try {
    ParseUyCsv(text, "uy.csv", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("uy.csv: whole periods, at least two left after the discarded ones") {
  const UyRecord r = ParseUyCsv(Uy(8), "uy.csv", {.period_samples = 4});
  CHECK(r.periods == 2);
  CHECK(r.sample_rate_hz == 10000);
  CHECK(r.u.size() == 8);
  // One period (4 rows): refused at the last row's line, naming the minimum.
  const std::string one = ErrorOf(Uy(4), {.period_samples = 4});
  CHECK_THAT(one, Catch::Contains("uy.csv:6") && Catch::Contains("rows") &&
                      Catch::Contains("1 whole periods") && Catch::Contains("fewer than 2"));
  // Three periods, one discarded: two are left; two discarded: one.
  CHECK(ParseUyCsv(Uy(12), "uy.csv", {.period_samples = 4, .discard_periods = 1}).periods == 3);
  CHECK_THAT(ErrorOf(Uy(12), {.period_samples = 4, .discard_periods = 2}),
             Catch::Contains("2 discarded"));
  CHECK_THAT(ErrorOf(Uy(10), {.period_samples = 4}), Catch::Contains("not a whole number"));
}

TEST_CASE("uy.csv: a non-finite row and a rate against the metadata name file, line, field") {
  std::string text = Uy(8);
  text.replace(text.find("\n2,2\n") + 1, 3, "2,nan");  // row 2 (line 5)
  CHECK_THAT(ErrorOf(text, {.period_samples = 4}),
             Catch::Contains("uy.csv:5") && Catch::Contains("'y'"));
  CHECK_THAT(ErrorOf(Uy(8), {.period_samples = 4, .sample_rate_hz = 20000}),
             Catch::Contains("uy.csv:1") && Catch::Contains("sample_rate_hz") &&
                 Catch::Contains("10000 Hz") && Catch::Contains("--sample-rate-hz is 20000"));
  CHECK(
      ParseUyCsv(Uy(8), "uy.csv", {.period_samples = 4, .sample_rate_hz = 10000}).sample_rate_hz ==
      10000);
  CHECK_THAT(ErrorOf(Uy(8, ""), {.period_samples = 4}),
             Catch::Contains("sample_rate_hz") && Catch::Contains("unknown"));
  CHECK(ParseUyCsv(Uy(8, ""), "uy.csv", {.period_samples = 4, .sample_rate_hz = 25000})
            .sample_rate_hz == 25000);
  CHECK_THAT(
      ErrorOf(Uy(8, "# sample_rate_hz = 10000\n# period_samples = 8\n"), {.period_samples = 4}),
      Catch::Contains("uy.csv:2") && Catch::Contains("period_samples"));
}

}  // namespace
}  // namespace rcbench
