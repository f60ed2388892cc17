#pragma once
// Parameters described once, as OMPL's ParamSet::declareParam: every field of a parameter struct
// (a solver's XxxParams) with its name, type (int, double, bool or an enum with named values),
// allowed range, default, reference and doc. Everything else derives from the description:
// XxxParams::validate(), setting fields by name from scenes and `--param key=value`, and the
// parameter tables of docs/solvers.md (docs/solvers.md, "Adding a solver", shows one).
//
//   const ParamDescription<MyParams>& myParams() {
//     static const ParamDescription<MyParams> d = ParamDescription<MyParams>("MyParams")
//         .add("steps", &MyParams::steps, ParamRange::atLeast(1), "Smith 2001", "moves per iteration")
//         .add("scale", &MyParams::scale, ParamRange::closed(0.0, 1.0), "", "step as a fraction of the range");
//     return d;
//   }
//   void MyParams::validate() const { myParams().validate(*this); }

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "arcik/errors.hpp"

namespace arcik {

enum class ParamType { Int, Double, Bool, Enum };

// "int", "double", "bool", "enum".
const char* paramTypeName(ParamType type);

// The values an Int or Double parameter may take besides being finite: min < x (min_open) or
// min <= x, and x < max (max_open) or x <= max; `zero` allows 0 outside that interval too (as
// "0 = automatic"). Int parameters are also bounded by the field's int range.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct ParamRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  bool zero = false;

  static ParamRange any() { return {}; }
  static ParamRange closed(double lo, double hi) { return {lo, hi, false, false, false}; }
  static ParamRange atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false, false}; }
  static ParamRange above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false, false}; }
  static ParamRange leftOpen(double lo, double hi) { return {lo, hi, true, false, false}; }   // (lo, hi]
  static ParamRange rightOpen(double lo, double hi) { return {lo, hi, false, true, false}; }  // [lo, hi)
  ParamRange orZero() const {
    ParamRange r = *this;
    r.zero = true;
    return r;
  }

  bool contains(double x) const;
  // As written in messages and docs: "[0, 1)", "> 0", ">= 1", "0 or [2, 1000000]".
  std::string text() const;
};

// One value given by name: an integer, a number, a boolean or a name (an enum value), or text
// still to be read by the parameter's type (from a command line: "50", "0.5", "true", "paper").
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
class ParamValue {
 public:
  using Variant = std::variant<bool, long long, double, std::string>;
  ParamValue(bool b) : v_(b) {}
  ParamValue(int i) : v_(static_cast<long long>(i)) {}
  ParamValue(long long i) : v_(i) {}
  ParamValue(double x) : v_(x) {}
  ParamValue(const char* s) : v_(std::string(s)) {}
  ParamValue(std::string s) : v_(std::move(s)) {}

  const Variant& value() const { return v_; }
  // As a person writes it: 50, 0.5 (shortest round-trip form), true, paper.
  std::string text() const;
  bool operator==(const ParamValue& o) const { return v_ == o.v_; }

 private:
  Variant v_;
};

// Parameter name -> value, as scenes (`solver.params`) and `--param key=value` give them.
using ParamMap = std::map<std::string, ParamValue>;

// One parameter as listed (registry, docs, did-you-mean), without the struct it belongs to.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct ParamInfo {
  std::string name;                 // "limit"; nested structs are prefixed: "pso.inertia"
  ParamType type = ParamType::Double;
  ParamRange range;                 // Int and Double
  std::vector<std::string> values;  // Enum: the names of the values, in the enum's order
  std::string default_value;        // as text: "0", "0.7298", "false", "karaboga"
  std::string reference;            // where the parameter (and its default) comes from
  std::string doc;                  // one sentence
  std::vector<std::string> rules;   // conditions across fields: "> f_min"

  // "integer >= 0", "[0, 1)", "true | false", "karaboga | paper", followed by the rules.
  std::string rangeText() const;
  // The value converted to the parameter's type and checked against its range: "" when it is
  // allowed, else what is wrong ("must be an integer in [1, 100000] (got 0)"). `out` receives
  // the typed value (long long, double, bool or the enum's index as long long).
  std::string check(const ParamValue& value, ParamValue* out = nullptr) const;
};

// The description of a parameter struct P (default-constructible): fields added once, in order.
// Thread safety: immutable after construction; const members may be called from any number of threads.
template <class P>
class ParamDescription {
 public:
  explicit ParamDescription(std::string struct_name) : struct_name_(std::move(struct_name)) {}

  ParamDescription& add(std::string name, int P::*field, ParamRange range, std::string reference, std::string doc) {
    return addNumber<int>(std::move(name), field, ParamType::Int, range, std::move(reference), std::move(doc));
  }
  ParamDescription& add(std::string name, double P::*field, ParamRange range, std::string reference,
                         std::string doc) {
    return addNumber<double>(std::move(name), field, ParamType::Double, range, std::move(reference), std::move(doc));
  }
  ParamDescription& add(std::string name, bool P::*field, std::string reference, std::string doc) {
    Field f;
    f.info = info(std::move(name), ParamType::Bool, {}, std::move(reference), std::move(doc));
    f.qualified = struct_name_ + "::" + f.info.name;
    f.get = [field](const P& p) { return ParamValue(p.*field); };
    f.set = [field](P& p, const ParamValue& v) { p.*field = std::get<bool>(v.value()); };
    return push(std::move(f));
  }
  // An enum whose values are 0, 1, ... named `names` in that order.
  template <class E>
  ParamDescription& add(std::string name, E P::*field, std::vector<std::string> names, std::string reference,
                         std::string doc) {
    static_assert(std::is_enum<E>::value, "a named-value parameter must be an enum");
    Field f;
    f.info = info(std::move(name), ParamType::Enum, {}, std::move(reference), std::move(doc));
    f.info.values = std::move(names);
    f.qualified = struct_name_ + "::" + f.info.name;
    f.get = [field](const P& p) { return ParamValue(static_cast<long long>(p.*field)); };
    f.set = [field](P& p, const ParamValue& v) { p.*field = static_cast<E>(std::get<long long>(v.value())); };
    return push(std::move(f));
  }
  // The fields of a nested struct (`pso` of PsoLmParams) as "prefix.name"; they validate with
  // the nested struct's own names ("PsoParams::inertia").
  template <class Q>
  ParamDescription& nest(const std::string& prefix, Q P::*member, const ParamDescription<Q>& inner) {
    for (const auto& g : inner.fields_) {
      Field f;
      f.info = g.info;
      f.info.name = prefix + "." + g.info.name;
      f.info.rules.clear();
      f.qualified = g.qualified;
      auto get = g.get;
      auto set = g.set;
      f.get = [member, get](const P& p) { return get(p.*member); };
      f.set = [member, set](P& p, const ParamValue& v) { set(p.*member, v); };
      fields_.push_back(std::move(f));
    }
    for (const auto& r : inner.rules_) {
      Rule s;
      s.field = prefix + "." + r.field;
      s.qualified = r.qualified;
      s.message = r.message;
      auto ok = r.ok;
      s.ok = [member, ok](const P& p) { return ok(p.*member); };
      addRule(std::move(s));
    }
    return *this;
  }
  // A condition across fields, reported at `field`: rule("f_max", ..., "> f_min").
  ParamDescription& rule(const std::string& field, std::function<bool(const P&)> ok, std::string condition) {
    Rule r;
    r.field = field;
    r.qualified = struct_name_ + "::" + field;
    r.message = std::move(condition);
    r.ok = std::move(ok);
    addRule(std::move(r));
    return *this;
  }

  const std::string& structName() const { return struct_name_; }

  // Every parameter, in the order added, with the defaults of P{}.
  std::vector<ParamInfo> params() const {
    std::vector<ParamInfo> out;
    for (const auto& f : fields_) out.push_back(f.info);
    return out;
  }

  // Throws ParameterError("<Struct>::<field>", "must be in [0, 1) (got 1)") for the first field
  // outside its range, then for the first rule that does not hold.
  void validate(const P& p) const { check(p, true); }

  // Sets one field by name; throws ParameterError(name, ...) for an unknown name (with a
  // did-you-mean), a wrong type or a value outside the field's range.
  void set(P& p, const std::string& name, const ParamValue& value) const {
    const Field& f = field(name);
    ParamValue typed(false);
    const std::string why = f.info.check(value, &typed);
    if (!why.empty()) throw ParameterError(name, why);
    f.set(p, typed);
  }

  // `base` with every entry of `values` set, validated; errors name the keys (set, then the rules).
  P make(const ParamMap& values, P base = P{}) const {
    for (const auto& [name, value] : values) set(base, name, value);
    check(base, false);
    return base;
  }

  // The current value of every field, by name.
  ParamMap values(const P& p) const {
    ParamMap out;
    for (const auto& f : fields_) out.emplace(f.info.name, shown(f, f.get(p)));
    return out;
  }

 private:
  template <class Q>
  friend class ParamDescription;

  struct Field {
    ParamInfo info;
    std::string qualified;  // "AbcParams::limit"
    std::function<ParamValue(const P&)> get;
    std::function<void(P&, const ParamValue&)> set;  // from a value `info.check` has typed
  };
  struct Rule {
    std::string field, qualified, message;
    std::function<bool(const P&)> ok;
  };

  static ParamInfo info(std::string name, ParamType type, ParamRange range, std::string reference, std::string doc) {
    ParamInfo i;
    i.name = std::move(name);
    i.type = type;
    i.range = range;
    i.reference = std::move(reference);
    i.doc = std::move(doc);
    return i;
  }

  template <class T>
  ParamDescription& addNumber(std::string name, T P::*field, ParamType type, ParamRange range, std::string reference,
                              std::string doc) {
    if (type == ParamType::Int) {
      // The field's own range bounds what text may give.
      range.min = std::max(range.min, static_cast<double>(std::numeric_limits<int>::min()));
      range.max = std::min(range.max, static_cast<double>(std::numeric_limits<int>::max()));
    }
    Field f;
    f.info = info(std::move(name), type, range, std::move(reference), std::move(doc));
    f.qualified = struct_name_ + "::" + f.info.name;
    f.get = [field](const P& p) {
      if constexpr (std::is_same<T, int>::value) return ParamValue(static_cast<long long>(p.*field));
      else return ParamValue(p.*field);
    };
    f.set = [field](P& p, const ParamValue& v) {
      if constexpr (std::is_same<T, int>::value) p.*field = static_cast<int>(std::get<long long>(v.value()));
      else p.*field = std::get<double>(v.value());
    };
    return push(std::move(f));
  }

  ParamDescription& push(Field f) {
    f.info.default_value = shown(f, f.get(P{})).text();
    fields_.push_back(std::move(f));
    return *this;
  }

  void addRule(Rule r) {
    for (auto& f : fields_)
      if (f.info.name == r.field) f.info.rules.push_back(r.message);
    rules_.push_back(std::move(r));
  }

  // An enum's index as its name.
  static ParamValue shown(const Field& f, const ParamValue& v) {
    if (f.info.type != ParamType::Enum) return v;
    const long long i = std::get<long long>(v.value());
    if (i >= 0 && i < static_cast<long long>(f.info.values.size())) return ParamValue(f.info.values[static_cast<std::size_t>(i)]);
    return v;
  }

  const Field& field(const std::string& name) const;

  void check(const P& p, bool qualified) const {
    for (const auto& f : fields_) {
      const std::string why = f.info.check(shown(f, f.get(p)));
      if (!why.empty()) throw ParameterError(qualified ? f.qualified : f.info.name, why);
    }
    for (const auto& r : rules_)
      if (!r.ok(p))
        throw ParameterError(qualified ? r.qualified : r.field,
                             (r.message[0] == '>' || r.message[0] == '<' ? "must be " : "must satisfy ") + r.message);
  }

  std::string struct_name_;
  std::vector<Field> fields_;
  std::vector<Rule> rules_;
};

// The hint of an error message for a misspelt name: "; did you mean 'limit'?" when `word` is a
// near miss of one of `candidates` (at most 2 edits, fewer than half the word, or a nested name
// given without its prefix: "inertia" for "pso.inertia"), else "".
std::string didYouMeanHint(const std::string& word, const std::vector<std::string>& candidates);
// The names comma-separated, as error messages list them: "a, b, c".
std::string joinedNames(const std::vector<std::string>& names);

template <class P>
const typename ParamDescription<P>::Field& ParamDescription<P>::field(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& f : fields_) {
    if (f.info.name == name) return f;
    names.push_back(f.info.name);
  }
  const std::string hint = didYouMeanHint(name, names);
  throw ParameterError(name, "unknown parameter of " + struct_name_ +
                                 (hint.empty() ? (names.empty() ? " (it has none)" : " (known: " + joinedNames(names) + ")")
                                               : hint));
}

}  // namespace arcik
