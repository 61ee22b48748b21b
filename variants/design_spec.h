// A design's specification: the typed spec record its design function wrote (e.g.
// StandardRcSpec, FirInverseRcRecord), with a named view of it for design.json and
// reports. A record lists its values once, each with its design.json key, its range and,
// for a value that restates a block, its name among design.json's gains:
//   struct StandardRcSpec {
//     int m1_samples = 4; ...
//     static constexpr const char* kKind = "standard-rc spec";
//     static const std::vector<SpecField<StandardRcSpec>>& SpecFields();
//   };
//   d.spec = s;                                                 // a design function
//   const StandardRcSpec& s = d.spec.As<StandardRcSpec>("who");  // code that reads it
//   for (const SpecEntry& e : d.spec) Write(e.key, e.value);     // design.json
// design.json may leave spec values out (they restate the design); a record read from such
// a file names them in unstated(), and As refuses it.
#pragma once

#include <any>
#include <climits>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "variants/fir_design.h"

namespace rcbench {

// What a spec value is inside the library: a number, a window choice (a whole number in
// [0, kLastWindowIndex] in design.json) or an on/off choice (0 or 1). Taken from the
// member's type.
enum class SpecKind { kNumber, kWindow, kSwitch };

// The range a design function allows for a spec value (the spec struct's comments): a
// value outside it is one no design could have written. `nyquist`: the upper end is
// 1/(2 Ts) of the design's sample_period_s; `whole`: an integer.
struct SpecRange {
  const char* key;
  double lo, hi;
  bool lo_open, hi_open, nyquist, whole;
  const char* unit;
  const char* by;  // the design function
  SpecKind kind = SpecKind::kNumber;
};

// A value with no range of its own (a count the file checks restate against a block).
inline SpecRange Unranged(const char* key, const char* by) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {key, -kInf, kInf, false, false, false, false, "", by};
}

// Where a record's value comes from when a design is read: its design.json spec key, or
// the design's own sample period or actuator limits (not written in the spec object).
enum class SpecSource { kSpec, kSamplePeriod, kUMin, kUMax };

// What a spec value means beyond its key, for reports: the cut-off of the learning
// filter (Q, F or H1: the band the memory learns in).
enum class SpecRole { kNone, kLearningBand };

// One value of record R.
template <class R>
struct SpecField {
  SpecRange range;             // its key and range (kSpec)
  const char* gain = nullptr;  // also written as gains.<gain> (a value restating a block)
  SpecSource source = SpecSource::kSpec;
  SpecRole role = SpecRole::kNone;
  bool optional = false;  // a std::optional member: absent when empty
  std::function<double(const R&)> get;
  std::function<void(R&, double)> set;
  std::function<bool(const R&)> present;
};

namespace spec_detail {
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
double ToNumber(const T& m) {
  if constexpr (IsOptional<T>::value)
    return m ? static_cast<double>(*m) : 0.0;
  else if constexpr (std::is_same_v<T, Window>)
    return static_cast<double>(static_cast<int>(m));
  else if constexpr (std::is_same_v<T, bool>)
    return m ? 1.0 : 0.0;
  else
    return static_cast<double>(m);
}
// `v` has passed the field's range (design.json) or comes from a record.
template <class T>
void FromNumber(T& m, double v) {
  if constexpr (IsOptional<T>::value)
    m = static_cast<typename T::value_type>(v);
  else if constexpr (std::is_same_v<T, Window>)
    m = static_cast<Window>(static_cast<int>(v));
  else if constexpr (std::is_same_v<T, bool>)
    m = v != 0.0;
  else
    m = static_cast<T>(v);
}
// The member type's kind, and the range it forces: a window index, 0 or 1, an int.
template <class T>
SpecRange Typed(SpecRange r) {
  if constexpr (std::is_same_v<T, Window>) {
    r.kind = SpecKind::kWindow;
    r.lo = 0;
    r.hi = kLastWindowIndex;
    r.lo_open = r.hi_open = r.nyquist = false;
    r.whole = true;
  } else if constexpr (std::is_same_v<T, bool>) {
    r.kind = SpecKind::kSwitch;
    r.lo = 0;
    r.hi = 1;
    r.lo_open = r.hi_open = r.nyquist = false;
    r.whole = true;
  } else if constexpr (std::is_same_v<T, int>) {
    r.whole = true;
    r.lo = std::max(r.lo, static_cast<double>(INT_MIN));
    if (!r.nyquist) r.hi = std::min(r.hi, static_cast<double>(INT_MAX));
  }
  return r;
}
}  // namespace spec_detail

// The value held by member `m` of R (or of a base of R) under design.json key range.key;
// `gain`: its name among gains when it restates a block.
template <class R, class C, class T>
SpecField<R> SpecValue(T C::*m, SpecRange range, const char* gain = nullptr,
                       SpecRole role = SpecRole::kNone) {
  static_assert(std::is_base_of_v<C, R>, "m is a member of R or of a base of R");
  using V = std::conditional_t<spec_detail::IsOptional<T>::value, double, T>;
  SpecField<R> f;
  f.range = spec_detail::Typed<V>(range);
  f.gain = gain;
  f.role = role;
  f.optional = spec_detail::IsOptional<T>::value;
  f.get = [m](const R& r) { return spec_detail::ToNumber(r.*m); };
  f.set = [m](R& r, double v) { spec_detail::FromNumber(r.*m, v); };
  f.present = [m](const R& r) {
    if constexpr (spec_detail::IsOptional<T>::value)
      return (r.*m).has_value();
    else
      return true;
  };
  return f;
}

// A value computed from R (high-order-rc's order from its weights).
template <class R>
SpecField<R> SpecComputed(SpecRange range, double (*get)(const R&), void (*set)(R&, double)) {
  SpecField<R> f;
  f.range = range;
  f.get = get;
  f.set = set;
  f.present = [](const R&) { return true; };
  return f;
}

// A member the design itself holds (its sample period or a limit): not written in the spec
// object, taken from the design when one is read.
template <class R, class C>
SpecField<R> SpecFromDesign(double C::*m, SpecSource source) {
  static_assert(std::is_base_of_v<C, R>, "m is a member of R or of a base of R");
  SpecField<R> f = SpecValue<R>(m, Unranged("", ""));
  f.source = source;
  return f;
}

// Appends the rows of the values a spec struct holds that the design holds itself: its
// actuator limits (members u_min_v, u_max_v) and, if it has one, its sample_period_s.
template <class R>
void AddDesignHeldFields(std::vector<SpecField<R>>& fields) {
  if constexpr (requires { &R::sample_period_s; })
    fields.push_back(SpecFromDesign<R>(&R::sample_period_s, SpecSource::kSamplePeriod));
  fields.push_back(SpecFromDesign<R>(&R::u_min_v, SpecSource::kUMin));
  fields.push_back(SpecFromDesign<R>(&R::u_max_v, SpecSource::kUMax));
}

// The fields of record B seen through member `m` of R (high-order-rc's standard-rc part).
template <class R, class B>
std::vector<SpecField<R>> NestedSpecFields(const std::vector<SpecField<B>>& fields, B R::*m) {
  std::vector<SpecField<R>> out;
  for (const SpecField<B>& b : fields) {
    SpecField<R> f;
    f.range = b.range;
    f.gain = b.gain;
    f.source = b.source;
    f.role = b.role;
    f.optional = b.optional;
    f.get = [g = b.get, m](const R& r) { return g(r.*m); };
    f.set = [s = b.set, m](R& r, double v) { s(r.*m, v); };
    f.present = [p = b.present, m](const R& r) { return p(r.*m); };
    out.push_back(std::move(f));
  }
  return out;
}

// design.json's "spec" or "gains" object as numbers, by key.
using SpecValues = std::map<std::string, double>;

struct SpecEntry {
  std::string key;
  double value = 0.0;
  bool operator==(const SpecEntry&) const = default;
};

// What a design read from design.json supplies besides its spec and gains objects.
struct SpecContext {
  double sample_period_s = 0.0;
  double u_min_v = -std::numeric_limits<double>::infinity();
  double u_max_v = std::numeric_limits<double>::infinity();
};

class DesignSpec {
 public:
  DesignSpec() = default;
  // Implicit: a design function assigns its record, d.spec = s. Every value is stated.
  template <class R>
  DesignSpec(R record)  // NOLINT(google-explicit-constructor)
      : DesignSpec(std::move(record), {}) {}
  // A record whose values `unstated` (keys) were not given (design.json left them out).
  template <class R>
  DesignSpec(R record, std::vector<std::string> unstated) : kind_(R::kKind), unstated_(unstated) {
    for (const SpecField<R>& f : R::SpecFields()) {
      if (f.source != SpecSource::kSpec || !f.present(record) || IsUnstated(f.range.key)) continue;
      const double v = f.get(record);
      named_.push_back({f.range.key, v});
      if (f.gain) gains_[f.gain] = v;
      if (f.role == SpecRole::kLearningBand) learning_band_hz_ = v;
    }
    payload_ = std::make_shared<const R>(std::move(record));
  }

  // The named view in the record's field order (unstated and empty optional values left
  // out): design.json's spec object.
  const std::vector<SpecEntry>& named() const { return named_; }
  auto begin() const { return named_.begin(); }
  auto end() const { return named_.end(); }
  // The values restating a block, by their gains name (design.json writes them among gains).
  const SpecValues& gains() const { return gains_; }
  // The learning filter's cut-off, when the record has one and states it.
  std::optional<double> learning_band_hz() const { return learning_band_hz_; }
  const std::vector<std::string>& unstated() const { return unstated_; }
  const char* kind() const { return kind_; }

  // The typed record; throws std::invalid_argument naming `who` if it is another kind or
  // leaves a value unstated.
  template <class R>
  const R& As(const std::string& who) const {
    const auto* typed = std::any_cast<std::shared_ptr<const R>>(&payload_);
    if (!typed) Refuse(who + ": the design holds a " + kind_ + ", not a " + R::kKind);
    if (!unstated_.empty())
      Refuse(who + ": the design's " + kind_ + " does not state spec." + unstated_.front() +
             " (its design.json leaves it out)");
    return **typed;
  }
  bool operator==(const DesignSpec& o) const {
    return std::string(kind_) == o.kind_ && named_ == o.named_ && unstated_ == o.unstated_;
  }

 private:
  [[noreturn]] static void Refuse(const std::string& what);
  bool IsUnstated(const std::string& key) const {
    for (const std::string& k : unstated_)
      if (k == key) return true;
    return false;
  }
  std::vector<SpecEntry> named_;
  SpecValues gains_;
  std::optional<double> learning_band_hz_;
  std::any payload_;  // std::shared_ptr<const R>
  const char* kind_ = "no spec";
  std::vector<std::string> unstated_;
};

// Record R from design.json's spec and gains objects, whose values have passed R's
// ranges: a value is the spec key's, else its gains name's; neither leaves it unstated.
template <class R>
DesignSpec ReadSpec(const SpecValues& spec, const SpecValues& gains, const SpecContext& c) {
  R r{};
  std::vector<std::string> unstated;
  for (const SpecField<R>& f : R::SpecFields()) {
    switch (f.source) {
      case SpecSource::kSamplePeriod:
        f.set(r, c.sample_period_s);
        continue;
      case SpecSource::kUMin:
        f.set(r, c.u_min_v);
        continue;
      case SpecSource::kUMax:
        f.set(r, c.u_max_v);
        continue;
      case SpecSource::kSpec:
        break;
    }
    if (const auto it = spec.find(f.range.key); it != spec.end()) {
      f.set(r, it->second);
    } else if (const auto g = f.gain ? gains.find(f.gain) : gains.end(); g != gains.end()) {
      f.set(r, g->second);
    } else if (!f.optional) {
      unstated.push_back(f.range.key);
    }
  }
  return DesignSpec(std::move(r), std::move(unstated));
}

// A record kind's design.json schema: its spec keys with their ranges and gains names,
// and its reader (a variant descriptor's spec).
struct SpecFieldInfo {
  SpecRange range;
  const char* gain = nullptr;
};
struct SpecSchema {
  const char* kind = "no spec";
  std::vector<SpecFieldInfo> fields;  // the spec object's keys, in the record's order
  DesignSpec (*read)(const SpecValues& spec, const SpecValues& gains,
                     const SpecContext& c) = nullptr;
  std::vector<std::string> SpecKeys() const;
  std::vector<std::string> GainKeys() const;  // the restating gains
};

template <class R>
SpecSchema SpecSchemaOf() {
  SpecSchema s;
  s.kind = R::kKind;
  for (const SpecField<R>& f : R::SpecFields())
    if (f.source == SpecSource::kSpec) s.fields.push_back({f.range, f.gain});
  s.read = &ReadSpec<R>;
  return s;
}

}  // namespace rcbench
