// design.json: one controller design as a file.
//   {"schema_version": 1, "variant": "<name>", "structure": "<structure>", "sample_period_s": 1e-4,
//    "period_samples": 500, "gains": {"m1": 8, ...}, "spec": {...}, "notes": [...],
//    "blocks": {"Q": {"num": [...], "den": [...], "delay": 0}, "P1": {..., "delay": -8}}}
// Blocks keep their order (ordered_json). Coefficients ascend in z^-1; doubles are written
// round-trip exact, so reading a file back gives the identical controller.
//   WriteDesignFile("design.json", d);   ControllerDesign e = ReadDesignFile("design.json");
#pragma once

#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "variants/controller.h"

namespace rcbench {

// design.json's format version, written first as "schema_version". Version 1 is the format
// above; a file without the field is read as version 1. A file of a higher version is
// refused, naming the field and the versions this reader knows. A change of format raises
// it and adds a line to kDesignSchemaChanges saying what changed, which the reader quotes
// when it refuses a file of another version.
inline constexpr int kDesignSchemaVersion = 1;
// Line v - 1: what version v is.
inline constexpr const char* kDesignSchemaChanges[] = {
    "1: variant, structure, sample_period_s, period_samples, gains, spec, blocks, notes",
};
static_assert(std::size(kDesignSchemaChanges) == kDesignSchemaVersion,
              "one kDesignSchemaChanges line per design.json version");

// A design's "gains" and "spec" objects as design.json writes them (and reports show them):
// gains with the block set's gains (parallel-rc's K), the spec record's restating gains (Ki,
// m1, L, ...) and the finite actuator limits as "u_min_v" / "u_max_v"; spec with the
// record's named view, each window choice as its Window index and each on/off choice as 1
// or 0. Inside the library they are typed members of ControllerDesign; these maps exist
// only for files and display. A spec value a file leaves out is not written back.
std::map<std::string, double> GainEntries(const ControllerDesign& d);
std::map<std::string, double> SpecEntries(const ControllerDesign& d);

nlohmann::ordered_json DesignToJson(const ControllerDesign& d);
// Throws InputError naming `file` and the field (e.g. "blocks.Q.den") for a bad field, a
// key the format does not have (top level, block, gain or spec key, block name: each
// variant's own sets), a missing block, and a gain, spec value or period that disagrees
// with the blocks it restates: period_samples against the memory's lags (H's centre lag;
// H1's centre lag + H2's delay; 0 for pid-notch), m1/m2 and L/fir_taps/h1_taps/d + s/
// inverse_shift_samples exactly, PID gains (Kp, Ki, Kd and their spec copies) against
// their block's terms to 1e-9 of its coefficient scale (kGainRelTol, design_file.cc).
// Filter shapes (cut-offs, windows, notch, ZPETC factors) are not re-derived, but a spec
// value outside its design function's range (a cut-off or notch not in (0, Nyquist), ...)
// is refused: no design could have written it.
ControllerDesign DesignFromJson(const nlohmann::ordered_json& j, const std::string& file);
// ParseOrderedJson (syntax errors with line and column, repeated keys with their path and
// line) and DesignFromJson.
ControllerDesign ParseDesignJson(const std::string& text, const std::string& file);

// expected_variant non-empty: a design of another variant is rejected (InputError, field
// "variant"). The variant's blocks and structure are checked by building its controller.
ControllerDesign ReadDesignFile(const std::string& path, const std::string& expected_variant = "");
void WriteDesignFile(const std::string& path, const ControllerDesign& d);  // atomic

}  // namespace rcbench
