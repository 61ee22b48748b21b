// A design's blocks: the typed block set of its structure (e.g. PlugInRcBlocks,
// variants/structure.h), with a named view of it in field order for design.json, reports
// and messages. Code that runs or analyses a design reads the typed set; names exist for
// the file and the reader.
//   d.blocks = PlugInRcBlocks{q, p1, p2, dd, std::nullopt};
//   const PlugInRcBlocks& b = d.blocks.As<PlugInRcBlocks>("StandardRcController");
//   for (const NamedBlock& nb : d.blocks) Write(nb.name, nb.tf);
#pragma once

#include <any>
#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/transfer_function.h"

namespace rcbench {

struct NamedBlock {
  std::string name;     // the paper's name: H1, H2, H3, Q, P1, P2, D, N, H, C, PID
  TransferFunction tf;  // in z^-1; a lead z^m is delay = -m
};

// One block of a block set B: its name and its member, required (a TransferFunction) or
// optional (a std::optional<TransferFunction>; absent blocks are not in the named view).
template <class B>
struct BlockField {
  const char* name;
  TransferFunction B::*required = nullptr;
  std::optional<TransferFunction> B::*optional = nullptr;
};
template <class B>
constexpr BlockField<B> RequiredBlock(const char* name, TransferFunction B::*m) {
  return {name, m, nullptr};
}
template <class B>
constexpr BlockField<B> OptionalBlock(const char* name, std::optional<TransferFunction> B::*m) {
  return {name, nullptr, m};
}

// A scalar gain a block set B holds with its blocks (parallel-rc's K): its name among
// design.json's gains, and its member. Every listed gain is required.
template <class B>
struct GainField {
  const char* name;
  double B::*member;
};
template <class B>
constexpr GainField<B> BlockGain(const char* name, double B::*m) {
  return {name, m};
}

// A block set B lists its fields once and names itself; it may list gains in Gains():
//   struct Fig2RcBlocks {
//     TransferFunction h1, h2, h3;
//     static constexpr const char* kKind = "fig2-rc blocks";
//     static constexpr auto Fields() {
//       return std::array{RequiredBlock("H1", &Fig2RcBlocks::h1), ...};
//     }
//   };
struct BlockFieldInfo {
  std::string name;
  bool optional = false;
};

// The design.json gains of a set as (name, value), by name.
using BlockGainValues = std::map<std::string, double>;

template <class B>
constexpr auto GainFieldsOf() {
  if constexpr (requires { B::Gains(); })
    return B::Gains();
  else
    return std::array<GainField<B>, 0>{};
}

// A set whose gains are not one double each (high-order-rc's weights, a named choice written
// as w1..wm) gives instead GainNames() (every name it may hold), WriteGains(b, out) and
// ReadGains(b, gains), which throws BlockSetError naming the gain.
template <class B>
std::vector<std::string> GainNamesOf() {
  if constexpr (requires { B::GainNames(); }) {
    return B::GainNames();
  } else {
    std::vector<std::string> out;
    for (const GainField<B>& g : GainFieldsOf<B>()) out.push_back(g.name);
    return out;
  }
}

// A block set's refusal of its named form: `field` is the design.json field it names
// ("blocks.H2", "gains.K").
class BlockSetError : public std::invalid_argument {
 public:
  BlockSetError(std::string field, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

template <class B>
std::vector<BlockFieldInfo> BlockFieldsOf() {
  std::vector<BlockFieldInfo> out;
  for (const BlockField<B>& f : B::Fields()) out.push_back({f.name, f.optional != nullptr});
  return out;
}

namespace blocks_detail {
[[noreturn]] void Refuse(const std::string& what);
[[noreturn]] void Refuse(const std::string& field, const std::string& what);
std::string Names(const std::vector<BlockFieldInfo>& fields);
}  // namespace blocks_detail

// B from (name, block) pairs: every required block once, optional ones at most once, no
// other name; and each of B's gains from `gains` (other keys are not B's and are left).
// Throws std::invalid_argument naming the block or gain and B's fields.
template <class B>
B BlocksFromNamed(const std::vector<NamedBlock>& named, const BlockGainValues& gains = {}) {
  B out{};
  if constexpr (requires { B::ReadGains(out, gains); }) {
    B::ReadGains(out, gains);
  } else {
    for (const GainField<B>& g : GainFieldsOf<B>()) {
      const auto it = gains.find(g.name);
      if (it == gains.end())
        blocks_detail::Refuse(
            std::string("gains.") + g.name,
            std::string("gain '") + g.name + "' is missing (the " + B::kKind + " hold it)");
      out.*g.member = it->second;
    }
  }
  const auto fields = B::Fields();
  std::array<bool, fields.size()> seen{};
  for (const NamedBlock& nb : named) {
    std::size_t i = 0;
    while (i < fields.size() && nb.name != fields[i].name) ++i;
    if (i == fields.size())
      blocks_detail::Refuse("blocks." + nb.name,
                            "block '" + nb.name + "' is not one of the " + B::kKind + " (" +
                                blocks_detail::Names(BlockFieldsOf<B>()) + ")");
    if (seen[i])
      blocks_detail::Refuse("blocks." + nb.name, "block '" + nb.name + "' is given twice");
    seen[i] = true;
    if (fields[i].required)
      out.*fields[i].required = nb.tf;
    else
      out.*fields[i].optional = nb.tf;
  }
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].required && !seen[i])
      blocks_detail::Refuse(std::string("blocks.") + fields[i].name,
                            std::string("block '") + fields[i].name + "' is missing (the " +
                                B::kKind + " are " + blocks_detail::Names(BlockFieldsOf<B>()) +
                                ")");
  return out;
}

class DesignBlocks;
// The reader of block set B's named form (a structure descriptor's blocks_from_named).
template <class B>
DesignBlocks ReadBlocks(const std::vector<NamedBlock>& named, const BlockGainValues& gains);

class DesignBlocks {
 public:
  DesignBlocks() = default;
  // Implicit: a design function assigns its block set, d.blocks = Fig2RcBlocks{...}.
  template <class B>
  DesignBlocks(B typed)  // NOLINT(google-explicit-constructor)
      : kind_(B::kKind), from_named_(&ReadBlocks<B>) {
    for (const BlockField<B>& f : B::Fields()) {
      if (f.required)
        named_.push_back({f.name, typed.*f.required});
      else if (typed.*f.optional)
        named_.push_back({f.name, *(typed.*f.optional)});
    }
    if constexpr (requires { B::WriteGains(typed, gains_); })
      B::WriteGains(typed, gains_);
    else
      for (const GainField<B>& g : GainFieldsOf<B>()) gains_[g.name] = typed.*g.member;
    payload_ = std::make_shared<const B>(std::move(typed));
  }

  // The named view, in the block set's field order (absent optional blocks left out).
  const std::vector<NamedBlock>& named() const { return named_; }
  auto begin() const { return named_.begin(); }
  auto end() const { return named_.end(); }
  std::size_t size() const { return named_.size(); }
  bool empty() const { return named_.empty(); }
  const NamedBlock& operator[](std::size_t i) const { return named_.at(i); }
  // The set's gains (design.json writes them among "gains").
  const BlockGainValues& gains() const { return gains_; }
  // The block called `name`, or null.
  const TransferFunction* Find(const std::string& name) const;
  // The set's kind ("plug-in blocks"), or "no blocks".
  const char* kind() const { return kind_; }

  // The typed set; throws std::invalid_argument naming `who`, this set's kind and B's if
  // these blocks are not a B.
  template <class B>
  const B& As(const std::string& who) const {
    const auto* typed = std::any_cast<std::shared_ptr<const B>>(&payload_);
    if (!typed) blocks_detail::Refuse(who + ": the design holds " + kind_ + ", not " + B::kKind);
    return **typed;
  }
  template <class B>
  bool Is() const {
    return std::any_cast<std::shared_ptr<const B>>(&payload_) != nullptr;
  }

  // The same kind of block set with block `name` set to `tf` (added if it is an absent
  // optional block). Throws std::invalid_argument for a name not of this set.
  DesignBlocks With(const std::string& name, const TransferFunction& tf) const;
  // The same kind of block set with gain `name` set to `value` (one of its gains).
  DesignBlocks WithGain(const std::string& name, double value) const;

 private:
  std::vector<NamedBlock> named_;
  BlockGainValues gains_;
  std::any payload_;  // std::shared_ptr<const B>
  const char* kind_ = "no blocks";
  DesignBlocks (*from_named_)(const std::vector<NamedBlock>&, const BlockGainValues&) = nullptr;
};

template <class B>
DesignBlocks ReadBlocks(const std::vector<NamedBlock>& named, const BlockGainValues& gains) {
  return DesignBlocks(BlocksFromNamed<B>(named, gains));
}

}  // namespace rcbench
