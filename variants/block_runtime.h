// Per-sample realisation of one named LTI block, shared by every variant: a gain or pure
// delay (DelayLine), an FIR (core FirFilter, Dot()) or an IIR in factored form (core
// SosFilter, second-order sections paired by nearest roots). Plus the shared fault and
// actuator-limit helpers.
//   BlockFilter q(d.Block("Q"));   double y = q.Step(x);
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "core/filters.h"
#include "core/transfer_function.h"
#include "variants/controller.h"

namespace rcbench {

class BlockFilter {
 public:
  enum class Kind { kGain, kDelay, kFir, kIir };
  // Throws std::invalid_argument for a lead (total delay < 0): a lead is realised by the
  // structure (reading a buffer at a shorter lag), never by a block on its own.
  explicit BlockFilter(const TransferFunction& g);
  double Step(double x) noexcept;
  void Reset() noexcept;
  Kind kind() const noexcept { return kind_; }
  std::size_t state_bytes() const noexcept { return state_bytes_; }

 private:
  Kind kind_;
  double gain_ = 1.0;
  std::optional<DelayLine> delay_;
  std::optional<FirFilter> fir_;
  std::optional<SosFilter> sos_;
  std::size_t state_bytes_ = 0;
};

// Mirrored window over the last `length` inputs stored OLDEST FIRST: Window()[length-1]
// is the newest sample, so a Dot() over it consumes the sample just produced last.
class OldestFirstWindow {
 public:
  explicit OldestFirstWindow(std::size_t length)
      : length_(length < 1 ? 1 : length), buf_(2 * length_, 0.0) {}
  void Push(double x) noexcept {
    buf_[pos_] = x;
    buf_[pos_ + length_] = x;
    pos_ = pos_ + 1 == length_ ? 0 : pos_ + 1;
  }
  // Window()[j] = x[n - (length-1) + j] after pushing x[n].
  const double* Window() const noexcept { return buf_.data() + pos_; }
  // x[n-k] for the last pushed x[n], 0 <= k < length.
  double Lag(std::size_t k) const noexcept { return buf_[pos_ + length_ - 1 - k]; }
  std::size_t length() const noexcept { return length_; }
  void Reset() noexcept;
  std::size_t state_bytes() const noexcept { return buf_.size() * sizeof(double); }

 private:
  std::size_t length_;
  std::size_t pos_ = 0;
  std::vector<double> buf_;
};

// Actuator limits from gains "u_min_v" / "u_max_v" (absent = +-infinity).
// Throws std::invalid_argument unless u_min_v < u_max_v.
struct ActuatorLimits {
  double u_min_v = -std::numeric_limits<double>::infinity();
  double u_max_v = std::numeric_limits<double>::infinity();
  static ActuatorLimits FromDesign(const ControllerDesign& d);
  bool limited() const noexcept { return std::isfinite(u_min_v) || std::isfinite(u_max_v); }
};

// Shared per-sample bookkeeping: fault counting, command hold, clipping, and the
// conditional-integration flag. Usage in Step():
//   if (!guard.Accept(r, y)) return guard.held();      // fault: hold, count
//   const bool freeze = guard.Freeze(e);                // e would drive deeper into a limit
//   ... compute u_raw ...
//   return guard.Emit(u_raw);                           // clip, remember
class StepGuard {
 public:
  explicit StepGuard(ActuatorLimits limits) : limits_(limits) {}
  bool Accept(double r, double y) noexcept {
    if (std::isfinite(r) && std::isfinite(y)) return true;
    ++faults_;
    return false;
  }
  double held() const noexcept { return last_u_; }
  // True while the last command was clipped and an error of this sign would push it
  // further into the same limit (all controllers here have positive low-frequency gain).
  bool Freeze(double e) const noexcept {
    return (saturated_ > 0 && e > 0.0) || (saturated_ < 0 && e < 0.0);
  }
  double Emit(double u) noexcept {
    saturated_ = 0;
    if (u > limits_.u_max_v) u = limits_.u_max_v, saturated_ = 1;
    if (u < limits_.u_min_v) u = limits_.u_min_v, saturated_ = -1;
    if (!std::isfinite(u)) u = last_u_;  // never emit a non-finite command
    last_u_ = u;
    return u;
  }
  void Reset() noexcept { last_u_ = 0.0, saturated_ = 0, faults_ = 0; }
  long faults() const noexcept { return faults_; }
  int saturated() const noexcept { return saturated_; }

 private:
  ActuatorLimits limits_;
  double last_u_ = 0.0;
  int saturated_ = 0;
  long faults_ = 0;
};

}  // namespace rcbench
