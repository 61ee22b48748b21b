#include "variants/design_file.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/filters.h"
#include "io/input_error.h"
#include "variants/presets.h"

namespace rcbench {
namespace {

std::string TempPath(const std::string& name) {
  const char* b = std::getenv("RCBENCH_BUILD_DIR");
  const std::filesystem::path dir =
      std::filesystem::path(b ? b : std::filesystem::temp_directory_path().string()) /
      "variants_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST_CASE("design files round-trip to the identical controller", "[design_file]") {
  const std::string variant = GENERATE(from_range(VariantNames()));
  CAPTURE(variant);
  const ControllerDesign d = DesignFromPreset(variant, ControllerPresetNames(variant).front());
  const std::string path = TempPath(variant + ".json");
  WriteDesignFile(path, d);
  const ControllerDesign e = ReadDesignFile(path, variant);
  CHECK(e.variant == d.variant);
  CHECK(e.structure == d.structure);
  CHECK(e.sample_period_s == d.sample_period_s);
  CHECK(e.period_samples == d.period_samples);
  CHECK(e.gains == d.gains);
  CHECK(e.spec == d.spec);
  CHECK(e.notes == d.notes);
  REQUIRE(e.blocks.size() == d.blocks.size());
  for (std::size_t i = 0; i < d.blocks.size(); ++i) {
    CHECK(e.blocks[i].name == d.blocks[i].name);
    CHECK(e.blocks[i].tf.num == d.blocks[i].tf.num);  // bit-exact doubles
    CHECK(e.blocks[i].tf.den == d.blocks[i].tf.den);
    CHECK(e.blocks[i].tf.delay == d.blocks[i].tf.delay);
  }
  // The two controllers run the same coefficients; core Dot()'s SIMD blocking may depend on
  // the buffers' addresses, so two instances agree to round-off rather than bit for bit.
  constexpr double kInstanceRoundoff = 1e-12;  // relative, n eps sum|h x| of a 999-tap dot
  auto a = MakeController(d), b = MakeController(e);
  double worst = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const double r = std::sin(0.01 * n), y = 0.3 * std::cos(0.013 * n);
    const double ua = a->Step(r, y), ub = b->Step(r, y);
    worst = std::max(worst, std::abs(ua - ub) / std::max(1.0, std::abs(ua)));
  }
  CHECK(worst <= kInstanceRoundoff);
}

TEST_CASE("design files: wrong variant and bad fields are rejected with file and field",
          "[design_file]") {
  const ControllerDesign d = DesignFromPreset("pid-notch", "paper-noncausal-fir");
  const std::string path = TempPath("pid.json");
  WriteDesignFile(path, d);
  try {
    ReadDesignFile(path, "standard-rc");
    FAIL("a pid-notch design was accepted as standard-rc");
  } catch (const InputError& e) {
    CHECK(e.file() == path);
    CHECK(e.field() == "variant");
    CHECK(std::string(e.what()).find("expected 'standard-rc'") != std::string::npos);
  }
  auto write = [&](const nlohmann::ordered_json& j) {
    std::ofstream(path) << j.dump();
    return path;
  };
  nlohmann::ordered_json j = DesignToJson(d);
  j["blocks"]["N"]["den"] = "x";
  try {
    ReadDesignFile(write(j));
    FAIL("bad den accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "blocks.N.den");
  }
  // An IIR block longer than second-order sections allow (found by the design fuzzer: a
  // 741-coefficient notch numerator was still being factored after 13 s under ASan).
  j = DesignToJson(d);
  j["blocks"]["N"]["num"] = std::vector<double>(kMaxSosOrder + 2, 0.01);
  try {
    ReadDesignFile(write(j));
    FAIL("an IIR block of degree kMaxSosOrder + 1 accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "blocks.N.num");
    CHECK_THAT(e.what(), Catch::Contains("allows 1 to 65"));
  }
  j = DesignToJson(d);
  j.erase("sample_period_s");
  CHECK_THROWS_AS(ReadDesignFile(write(j)), InputError);
  // 2^64 - 1 is an unsigned JSON integer: it must not wrap to a delay of -1 (a lead).
  j = DesignToJson(d);
  {
    std::ofstream out(path);
    std::string text = j.dump();
    const std::string key = "\"delay\":";
    const std::size_t at = text.find(key);
    REQUIRE(at != std::string::npos);
    const std::size_t end = text.find_first_of(",}", at);
    text.replace(at + key.size(), end - at - key.size(), "18446744073709551615");
    out << text;
  }
  try {
    ReadDesignFile(path);
    FAIL("delay 2^64 - 1 accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.field()), Catch::EndsWith(".delay"));
    CHECK_THAT(e.what(), Catch::Contains("18446744073709551615"));
  }
  j = DesignToJson(d);
  j["structure"] = "plug-in-rc";  // blocks of a pid-notch do not form a plug-in RC
  try {
    ReadDesignFile(write(j));
    FAIL("inconsistent structure accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "blocks");
  }
  std::ofstream(path) << "{not json";
  CHECK_THROWS_AS(ReadDesignFile(path), InputError);
  CHECK_THROWS_AS(ReadDesignFile(TempPath("missing.json")), InputError);
}

}  // namespace
}  // namespace rcbench
