// The checks of design.json's values that restate a block, which a variant descriptor runs
// on a file (its keys and ranges are its spec record's table, variants/design_spec.h; its
// blocks are its structure's block set). variants/design_file.cc applies them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "variants/controller.h"

namespace rcbench {

// design.json's "gains" or "spec" object, as read (variants/design_file.cc).
using DesignFileValues = SpecValues;

// The checks a variant's schema runs on a design read from `file`: each throws InputError
// naming the file and field. The gains and spec values are the file's, as numbers.
class DesignFileCheck {
 public:
  DesignFileCheck(const ControllerDesign& d, const DesignFileValues& gains,
                  const DesignFileValues& spec, const std::string& file)
      : d_(d), gains_(gains), spec_(spec), file_(file) {}
  const ControllerDesign& design() const { return d_; }

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const;
  // The file's `section`.`key` (gains or spec), or null.
  const double* Find(const std::string& section, const std::string& key) const;
  // `section`.`key` (gains or spec), if present, equals the integer `expected` exactly;
  // `why` says where the expected value comes from.
  void Exact(const std::string& section, const std::string& key, long long expected,
             const std::string& why) const;
  // spec.<key> restates gains.<gain> (both written from one value).
  void Copy(const std::string& key, const std::string& gain) const;
  // The gains / spec keys naming the PID terms of block `block` (a DesignPid block) agree
  // with it; an empty key is not checked.
  void PidGains(const std::string& block, const std::string& kp_gain, const std::string& kp_spec,
                const std::string& ki_gain, const std::string& ki_spec, const std::string& kd_gain,
                const std::string& kd_spec) const;
  // spec.<key>, if present, is a whole number in [0, hi]; `what` names the bound.
  void WholeAtMost(const std::string& key, double hi, const std::string& what) const;
  // fig2-rc: period_samples is the memory's lag, N = centre lag of H1 (linear phase) + H2's
  // delay, and spec.period_samples / spec.h1_taps restate N and H1's taps. Returns H2's
  // delay, or -1 when the blocks are not FIRs (the controller refuses them).
  long Fig2Memory() const;

 private:
  const ControllerDesign& d_;
  const DesignFileValues& gains_;
  const DesignFileValues& spec_;
  const std::string& file_;
};

}  // namespace rcbench
