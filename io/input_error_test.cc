#include "io/input_error.h"

#include <catch2/catch.hpp>

namespace rcbench {
namespace {

TEST_CASE("input error: message names file, line and field", "[io]") {
  const InputError e("uy.csv", 12, "y", "must be finite, got 'nan'");
  CHECK(std::string(e.what()) == "uy.csv:12: field 'y': must be finite, got 'nan'");
  CHECK(e.file() == "uy.csv");
  CHECK(e.line() == 12);
  CHECK(e.field() == "y");
  // Line 0 and an empty field are left out rather than printed as noise.
  CHECK(std::string(InputError("m.json", 0, "", "missing").what()) == "m.json: missing");
  // It is an invalid_argument, so the CLI maps it to exit code 2 with the others.
  const std::invalid_argument& base = e;
  CHECK_THAT(base.what(), Catch::Contains("uy.csv:12"));
}

}  // namespace
}  // namespace rcbench
