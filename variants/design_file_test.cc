#include "variants/design_file.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

#include "core/filters.h"
#include "io/input_error.h"
#include "variants/noncausal_fir_rc.h"
#include "variants/pid_notch.h"
#include "variants/presets.h"
#include "variants/registry.h"
#include "variants/standard_rc.h"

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
  CHECK(GainEntries(e) == GainEntries(d));
  CHECK(e.limits == d.limits);
  CHECK(e.spec == d.spec);
  CHECK(e.spec.kind() == std::string(d.spec.kind()));
  CHECK(e.spec.unstated().empty());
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
  j["structure"] = "plug-in-rc";  // a pid-notch is a feedback design
  try {
    ReadDesignFile(write(j));
    FAIL("inconsistent structure accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "structure");
    CHECK_THAT(e.what(), Catch::Contains("'feedback'"));
  }
  std::ofstream(path) << "{not json";
  CHECK_THROWS_AS(ReadDesignFile(path), InputError);
  CHECK_THROWS_AS(ReadDesignFile(TempPath("missing.json")), InputError);
}

using Json = nlohmann::ordered_json;

// The field of the InputError DesignFromJson throws for `j`, or "(accepted)".
std::string RefusedField(const Json& j) {
  try {
    DesignFromJson(j, "d.json");
  } catch (const InputError& e) {
    CHECK(e.file() == "d.json");
    return e.field();
  }
  return "(accepted)";
}

TEST_CASE("design files: every design the project writes reads back", "[design_file]") {
  // Both presets of every variant (what `rcbench design --preset` and fuzz/make_design_seeds
  // write), and the keys only some specifications write: actuator limits, no notch, Ki = 0,
  // a short FIR.
  std::vector<ControllerDesign> designs;
  for (const std::string& v : VariantNames())
    for (const std::string& p : ControllerPresetNames(v)) designs.push_back(DesignFromPreset(v, p));
  PidNotchSpec pid = PidNotchPresetSpec("paper-noncausal-fir");
  pid.notch = false;
  pid.kp = 0.05;
  pid.kd_s = 2e-6;
  pid.u_min_v = -3.0;
  pid.u_max_v = 3.0;
  designs.push_back(DesignPidNotch(pid));
  pid.ki_per_s = 0.0;
  designs.push_back(DesignPidNotch(pid));
  StandardRcSpec src = StandardRcPresetSpec("paper-fir-inversion");
  src.notch = false;
  src.u_max_v = 10.0;
  designs.push_back(DesignStandardRc(src));
  NoncausalFirRcSpec nc = NoncausalFirRcPresetSpec("paper-noncausal-fir");
  nc.c_ki_per_s = 0.0;
  nc.fir_taps = 41;
  nc.window = Window::kHann;
  nc.u_min_v = -5.0;
  designs.push_back(DesignNoncausalFirRc(nc));
  for (const ControllerDesign& d : designs) {
    CAPTURE(d.variant);
    const ControllerDesign e = ParseDesignJson(DesignToJson(d).dump(2), "rt.json");
    CHECK(GainEntries(e) == GainEntries(d));
    CHECK(e.limits == d.limits);
    CHECK(e.spec == d.spec);
    CHECK(e.period_samples == d.period_samples);
  }
}

TEST_CASE("design files: keys the format does not have are refused, naming the key",
          "[design_file]") {
  const Json good = DesignToJson(DesignFromPreset("standard-rc", "paper-noncausal-fir"));
  REQUIRE(RefusedField(good) == "(accepted)");
  struct Case {
    std::string what, field;
    std::function<void(Json&)> edit;
  };
  const std::vector<Case> cases{
      {"top-level key", "gain", [](Json& j) { j["gain"] = 1.0; }},
      {"block key", "blocks.Q.dly", [](Json& j) { j["blocks"]["Q"]["dly"] = 0; }},
      {"block of another variant", "blocks.H",
       [](Json& j) { j["blocks"]["H"] = j["blocks"]["Q"]; }},
      {"missing block", "blocks.D", [](Json& j) { j["blocks"].erase("D"); }},
      // A misspelt limit is refused; kept and ignored, the controller would run unlimited.
      {"gain", "gains.u_max", [](Json& j) { j["gains"]["u_max"] = 5.0; }},
      {"spec key", "spec.cutoff_hz", [](Json& j) { j["spec"]["cutoff_hz"] = 100.0; }},
      {"limits the wrong way round", "gains.u_max_v",
       [](Json& j) {
         j["gains"]["u_min_v"] = 1.0;
         j["gains"]["u_max_v"] = -1.0;
       }},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    Json j = good;
    c.edit(j);
    CHECK(RefusedField(j) == c.field);
  }
  // A key twice in one object (nlohmann kept the last one): field and line of the second.
  std::string text = good.dump(2);
  const std::size_t at = text.find("  \"period_samples\"");
  REQUIRE(at != std::string::npos);
  text.insert(at, "  \"period_samples\": 400,\n");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  try {
    ParseDesignJson(text, "d.json");
    FAIL("repeated period_samples accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "period_samples");
    CHECK(e.line() == line + 1);
    CHECK_THAT(e.what(), Catch::Contains("first at line " + std::to_string(line)));
  }
}

TEST_CASE("design files: schema_version is written first, absent reads as 1, another is refused",
          "[design_file]") {
  const Json good = DesignToJson(DesignFromPreset("standard-rc", "paper-noncausal-fir"));
  REQUIRE(good.begin().key() == "schema_version");
  CHECK(good["schema_version"] == kDesignSchemaVersion);
  // A file without the field is version 1, the format of every file without it.
  Json unversioned = good;
  unversioned.erase("schema_version");
  CHECK(RefusedField(unversioned) == "(accepted)");
  const ControllerDesign a = DesignFromJson(good, "a.json");
  const ControllerDesign b = DesignFromJson(unversioned, "b.json");
  CHECK(DesignToJson(a) == DesignToJson(b));
  struct Case {
    std::string what;
    Json value;
    std::string says;
  };
  const std::vector<Case> cases{
      {"newer", kDesignSchemaVersion + 1, "a file of a newer rcbench"},
      {"far newer (unsigned)", std::numeric_limits<unsigned long>::max(), "a file of a newer"},
      {"zero", 0, "is 0;"},
      {"negative", -1, "is -1;"},
      {"not an integer", 1.5, "must be an integer"},
      {"a string", "1", "must be an integer"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    Json j = good;
    j["schema_version"] = c.value;
    // A newer file may have keys this reader does not know: the version is named, not them.
    j["a_key_of_a_newer_format"] = 1;
    try {
      DesignFromJson(j, "d.json");
      FAIL("schema_version " + c.value.dump() + " accepted");
    } catch (const InputError& e) {
      CHECK(e.field() == "schema_version");
      CHECK_THAT(e.what(), Catch::Contains(c.says));
      CHECK_THAT(e.what(), Catch::Contains("versions 1 to " + std::to_string(kDesignSchemaVersion) +
                                           " (" + kDesignSchemaChanges[0]));
    }
  }
}

TEST_CASE("design files: gains, spec and period that disagree with the blocks are refused",
          "[design_file]") {
  struct Case {
    std::string variant, what, field;
    std::function<void(Json&)> edit;
  };
  const auto scale = [](Json& v, double f) { v = v.get<double>() * f; };
  const auto add = [](Json& v, int k) { v = v.get<long>() + k; };
  const std::vector<Case> cases{
      // pid-notch: no period memory; Kp, Ki, Kd against the PID block's terms.
      {"pid-notch", "a period", "period_samples", [](Json& j) { j["period_samples"] = 500; }},
      {"pid-notch", "Ki", "gains.Ki", [&](Json& j) { scale(j["gains"]["Ki"], 1.001); }},
      {"pid-notch", "Kp", "gains.Kp", [](Json& j) { j["gains"]["Kp"] = 0.01; }},
      {"pid-notch", "Kd", "gains.Kd", [](Json& j) { j["gains"]["Kd"] = 1e-6; }},
      {"pid-notch", "spec ki", "spec.ki_per_s", [&](Json& j) { scale(j["spec"]["ki_per_s"], 2); }},
      {"pid-notch", "spec notch", "spec.notch", [](Json& j) { j["spec"]["notch"] = 0.0; }},
      {"pid-notch", "Ki to 1e-12", "(accepted)",
       [&](Json& j) { scale(j["gains"]["Ki"], 1 + 1e-12); }},
      {"pid-notch", "notch removed with its spec", "(accepted)",
       [](Json& j) {
         j["blocks"].erase("N");
         j["spec"]["notch"] = 0.0;
       }},
      // standard-rc: N is the memory's own parameter; m1, m2 are the leads' lags.
      {"standard-rc", "N", "spec.period_samples", [&](Json& j) { add(j["period_samples"], -1); }},
      {"standard-rc", "m1", "gains.m1", [&](Json& j) { add(j["blocks"]["P1"]["delay"], 1); }},
      {"standard-rc", "spec m2", "spec.m2_samples", [](Json& j) { j["spec"]["m2_samples"] = 3; }},
      {"standard-rc", "Ki", "gains.Ki", [&](Json& j) { scale(j["gains"]["Ki"], 1.25); }},
      // A gain that restates a spec value is in that value's range (the record reads it).
      {"standard-rc", "Ki's range", "gains.Ki",
       [](Json& j) {
         j["spec"].erase("d_ki_per_s");
         j["gains"]["Ki"] = -5.0;
       }},
      {"standard-rc", "spec Ki", "spec.d_ki_per_s",
       [&](Json& j) { scale(j["spec"]["d_ki_per_s"], 0.5); }},
      {"standard-rc", "spec notch", "spec.notch", [](Json& j) { j["blocks"].erase("N"); }},
      {"standard-rc", "no spec, no gains", "(accepted)",
       [](Json& j) {
         j.erase("spec");
         j["gains"] = Json::object();
       }},
      // noncausal-fir-rc: H = z^-N F is centred on lag N.
      {"noncausal-fir-rc", "N", "period_samples", [&](Json& j) { add(j["period_samples"], 1); }},
      {"noncausal-fir-rc", "H's lags", "period_samples",
       [&](Json& j) { add(j["blocks"]["H"]["delay"], 1); }},
      {"noncausal-fir-rc", "L", "gains.L", [&](Json& j) { add(j["gains"]["L"], -2); }},
      {"noncausal-fir-rc", "spec L", "spec.fir_taps",
       [&](Json& j) { add(j["spec"]["fir_taps"], 2); }},
      {"noncausal-fir-rc", "no K", "gains.K", [](Json& j) { j["gains"].erase("K"); }},
      // high-order-rc: w1..wm are one of the named weight sets.
      {"high-order-rc", "weights", "gains.w1", [](Json& j) { j["gains"]["w2"] = -0.5; }},
      {"high-order-rc", "a third weight", "gains.w1", [](Json& j) { j["gains"]["w3"] = 0.0; }},
      {"high-order-rc", "no weights", "gains.w1",
       [](Json& j) {
         j["gains"].erase("w1");
         j["gains"].erase("w2");
       }},
      {"noncausal-fir-rc", "spec K", "spec.rc_gain",
       [&](Json& j) { scale(j["spec"]["rc_gain"], 1.1); }},
      {"noncausal-fir-rc", "Ki", "gains.Ki", [&](Json& j) { scale(j["gains"]["Ki"], 3); }},
      {"noncausal-fir-rc", "spec N", "spec.period_samples",
       [&](Json& j) { add(j["spec"]["period_samples"], 1); }},
      // zpetc-rc, fir-inverse-rc: H1's centre lag + H2's delay is N.
      {"zpetc-rc", "N", "period_samples", [&](Json& j) { add(j["period_samples"], 1); }},
      {"zpetc-rc", "H2", "period_samples", [&](Json& j) { add(j["blocks"]["H2"]["delay"], 1); }},
      {"zpetc-rc", "d + s", "spec.d", [&](Json& j) { add(j["spec"]["d"], 1); }},
      {"zpetc-rc", "h1_taps", "spec.h1_taps", [&](Json& j) { add(j["spec"]["h1_taps"], 2); }},
      {"zpetc-rc", "H2's leading zero counts", "(accepted)",
       [&](Json& j) {
         add(j["blocks"]["H2"]["delay"], -1);
         j["blocks"]["H2"]["num"] = {0.0, 1.0};
       }},
      {"fir-inverse-rc", "N", "period_samples", [&](Json& j) { add(j["period_samples"], -2); }},
      {"fir-inverse-rc", "shift", "spec.inverse_shift_samples",
       [&](Json& j) { add(j["spec"]["inverse_shift_samples"], 1); }},
      {"fir-inverse-rc", "H1 even", "period_samples",
       [](Json& j) { j["blocks"]["H1"]["num"].push_back(0.0); }},
  };
  std::map<std::string, Json> good;
  for (const std::string& v : VariantNames())
    good[v] = DesignToJson(DesignFromPreset(v, OwnPreset(v)));
  for (const Case& c : cases) {
    CAPTURE(c.variant, c.what);
    Json j = good.at(c.variant);
    c.edit(j);
    CHECK(RefusedField(j) == c.field);
  }
  // The message gives the value, what the blocks say and why.
  Json j = good.at("zpetc-rc");
  j["period_samples"] = 300;
  try {
    DesignFromJson(j, "d.json");
    FAIL("zpetc-rc N = 300 accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("= 300") && Catch::Contains("memory H1 H2 of 250"));
  }
}

TEST_CASE("design files: spec values outside their design function's range are refused",
          "[design_file]") {
  struct Case {
    std::string variant, key;
    double value;
    std::string expect;  // the refused field, or "(accepted)"
  };
  // The presets run at 10 kHz: Nyquist 5 kHz.
  const std::vector<Case> cases{
      {"pid-notch", "notch_freq_hz", 9000.0, "spec.notch_freq_hz"},
      {"pid-notch", "notch_freq_hz", 5000.0, "spec.notch_freq_hz"},
      {"pid-notch", "notch_freq_hz", 4999.0, "(accepted)"},
      {"pid-notch", "notch_zeta", -1.0, "spec.notch_zeta"},
      {"pid-notch", "notch_zeta", 1.0, "spec.notch_zeta"},
      {"standard-rc", "q_cutoff_hz", -5.0, "spec.q_cutoff_hz"},
      {"standard-rc", "q_cutoff_hz", 0.0, "spec.q_cutoff_hz"},
      {"standard-rc", "notch_freq_hz", 9000.0, "spec.notch_freq_hz"},
      {"standard-rc", "notch_zeta", -1.0, "spec.notch_zeta"},
      {"noncausal-fir-rc", "cutoff_hz", 6000.0, "spec.cutoff_hz"},
      {"noncausal-fir-rc", "window", 5.0, "spec.window"},
      {"noncausal-fir-rc", "window", 1.5, "spec.window"},
      {"noncausal-fir-rc", "kaiser_beta", 101.0, "spec.kaiser_beta"},
      {"zpetc-rc", "h1_cutoff_hz", -1.0, "spec.h1_cutoff_hz"},
      {"zpetc-rc", "h1_window", -1.0, "spec.h1_window"},
      {"zpetc-rc", "unacceptable_radius", 1.5, "spec.unacceptable_radius"},
      {"zpetc-rc", "s", 0.5, "spec.s"},
      {"zpetc-rc", "b_u_dc", 0.0, "spec.b_u_dc"},
      {"fir-inverse-rc", "inverse_window", 7.0, "spec.inverse_window"},
      {"fir-inverse-rc", "inverse_kaiser_beta", -2.0, "spec.inverse_kaiser_beta"},
      {"fir-inverse-rc", "inverse_max_hz", -1.0, "spec.inverse_max_hz"},
      {"fir-inverse-rc", "filled_bins", 500.0, "spec.filled_bins"},
      {"fir-inverse-rc", "zeroed_bins", 126.0, "(accepted)"},  // N/2 + 1 of N = 250
  };
  std::map<std::string, Json> good;
  for (const std::string& v : VariantNames())
    good[v] = DesignToJson(DesignFromPreset(v, OwnPreset(v)));
  for (const Case& c : cases) {
    CAPTURE(c.variant, c.key, c.value);
    Json j = good.at(c.variant);
    REQUIRE(j["spec"].contains(c.key));
    j["spec"][c.key] = c.value;
    CHECK(RefusedField(j) == c.expect);
  }
  // The message names the value, the range and the function whose range it is.
  Json j = good.at("standard-rc");
  j["spec"]["q_cutoff_hz"] = -5.0;
  try {
    DesignFromJson(j, "d.json");
    FAIL("q_cutoff_hz = -5 accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("= -5") && Catch::Contains("(0, 5000) Hz") &&
                             Catch::Contains("DesignButterworth1"));
  }
}

TEST_CASE("design files: the actuator limits are the design's typed limits, gains in the file",
          "[design_file]") {
  const double inf = std::numeric_limits<double>::infinity();
  PidNotchSpec pid = PidNotchPresetSpec("paper-noncausal-fir");
  pid.u_min_v = -inf;
  pid.u_max_v = 3.0;
  const ControllerDesign d = DesignPidNotch(pid);
  CHECK(d.limits.u_max_v == 3.0);
  CHECK(d.spec.gains().count("u_max_v") == 0);  // a limit is not a gain inside the library
  const Json j = DesignToJson(d);
  CHECK(j["gains"]["u_max_v"] == 3.0);
  CHECK_FALSE(j["gains"].contains("u_min_v"));  // the infinite bound is not written
  const ControllerDesign e = DesignFromJson(j, "d.json");
  CHECK(e.limits.u_min_v == -inf);
  CHECK(e.limits.u_max_v == 3.0);
  CHECK(e.spec == d.spec);
  CHECK(e.spec.As<PidNotchSpec>("test").u_max_v == 3.0);  // the record's limits are the design's
  // A limit written into a file reaches the controller: a large error clips at it.
  Json k = j;
  k["gains"]["u_min_v"] = -0.25;
  k["gains"]["u_max_v"] = 0.5;
  const ControllerDesign f = DesignFromJson(k, "d.json");
  CHECK(f.limits == ActuatorLimits{-0.25, 0.5});
  CHECK(f.spec.gains().count("u_min_v") == 0);
  CHECK(f.spec.As<PidNotchSpec>("test").u_min_v == -0.25);
  auto c = MakeController(f);
  double u = 0.0;
  for (int n = 0; n < 5; ++n) u = c->Step(1e6, 0.0);
  CHECK(u == 0.5);
  for (int n = 0; n < 5; ++n) u = c->Step(-1e6, 0.0);
  CHECK(u == -0.25);
}

TEST_CASE("design files: window and on/off choices are typed inside, numbers in the file",
          "[design_file]") {
  NoncausalFirRcSpec nc = NoncausalFirRcPresetSpec("paper-noncausal-fir");
  nc.window = Window::kHamming;
  const ControllerDesign d = DesignNoncausalFirRc(nc);
  CHECK(d.spec.As<NoncausalFirRcSpec>("test").window == Window::kHamming);
  Json j = DesignToJson(d);
  CHECK(j["spec"]["window"] == static_cast<double>(static_cast<int>(Window::kHamming)));
  j["spec"]["window"] = 4.0;  // kaiser
  CHECK(DesignFromJson(j, "d.json").spec.As<NoncausalFirRcSpec>("test").window == Window::kKaiser);

  PidNotchSpec pid = PidNotchPresetSpec("paper-noncausal-fir");
  pid.notch = false;
  const ControllerDesign p = DesignPidNotch(pid);
  CHECK(p.spec.As<PidNotchSpec>("test").notch == false);
  Json pj = DesignToJson(p);
  CHECK(pj["spec"]["notch"] == 0.0);
  CHECK_FALSE(DesignFromJson(pj, "d.json").spec.As<PidNotchSpec>("test").notch);
  // An on/off choice is 0 or 1: another number is refused at the boundary, naming the field
  // and the range (the schema's row), before any check of the blocks it restates.
  for (double bad : {0.5, 2.0, -1.0}) {
    CAPTURE(bad);
    pj["spec"]["notch"] = bad;
    try {
      DesignFromJson(pj, "d.json");
      FAIL("notch = " << bad << " accepted");
    } catch (const InputError& e) {
      CHECK(e.field() == "spec.notch");
      CHECK_THAT(e.what(), Catch::Contains("a whole number in [0, 1]"));
    }
  }
}

TEST_CASE("design schemas: every typed spec row has its type's range", "[design_file]") {
  for (const VariantDescriptor& v : Variants())
    for (const SpecFieldInfo& f : v.spec.fields) {
      const SpecRange& r = f.range;
      CAPTURE(v.name, r.key);
      if (r.kind == SpecKind::kNumber) continue;
      CHECK(r.whole);
      CHECK(r.lo == 0.0);
      CHECK_FALSE(r.lo_open);
      CHECK_FALSE(r.hi_open);
      CHECK_FALSE(r.nyquist);
      CHECK(r.hi == (r.kind == SpecKind::kWindow ? kLastWindowIndex : 1.0));
    }
}

TEST_CASE("design schemas: each variant's spec keys are its design's named view", "[design_file]") {
  // The schema and the design's named spec come from one table: a design function writes
  // every key the schema allows (snr_db only on an identified stage preset), and a file
  // that leaves values out reads back as a record that names them and refuses typed use.
  for (const VariantDescriptor& v : Variants()) {
    CAPTURE(v.name);
    const ControllerDesign d = v.design_from_stage(v.own_stage);
    CHECK(d.spec.kind() == std::string(v.spec.kind));
    std::vector<std::string> keys;
    for (const SpecEntry& e : d.spec) keys.push_back(e.key);
    CHECK(keys == v.spec.SpecKeys());
    CHECK(d.spec.unstated().empty());
    // A value no gain restates, left out of the file.
    std::string left_out;
    for (const SpecFieldInfo& f : v.spec.fields)
      if (!f.gain && left_out.empty()) left_out = f.range.key;
    REQUIRE_FALSE(left_out.empty());
    Json j = DesignToJson(d);
    j["spec"].erase(left_out);
    const ControllerDesign e = DesignFromJson(j, "d.json");
    CHECK(e.spec.unstated() == std::vector<std::string>{left_out});
    CHECK(DesignToJson(e)["spec"] == j["spec"]);  // what the file states, and no more
    CHECK(DesignToJson(e)["gains"] == j["gains"]);
    CHECK_NOTHROW(MakeController(e));  // the blocks run; the spec only restates them
  }
  // A value a gain restates is stated by the gain alone.
  const ControllerDesign s = DesignFromPreset("standard-rc", "paper-noncausal-fir");
  Json j = DesignToJson(s);
  j["spec"].erase("d_ki_per_s");
  CHECK(DesignFromJson(j, "d.json").spec == s.spec);
  j["spec"].erase("q_cutoff_hz");
  const ControllerDesign e = DesignFromJson(j, "d.json");
  CHECK_THROWS_WITH(e.spec.As<StandardRcSpec>("the search"),
                    "the search: the design's standard-rc spec does not state spec.q_cutoff_hz "
                    "(its design.json leaves it out)");
  CHECK_FALSE(e.spec.learning_band_hz());
  CHECK(s.spec.learning_band_hz() == s.spec.As<StandardRcSpec>("test").q_cutoff_hz);
}

}  // namespace
}  // namespace rcbench
