// Relations between the fields of the model's options: a value that must lie
// in a range set by other fields (piston.cm_from_skirt_m inside (0,
// piston.length_m)), or a condition on several fields (the memory of the grid).
// Each relation is stated once, as data, beside the validate() that evaluates
// it (model/piston_options.cc, kinematics.cc, cylinder_pressure.cc); a field is
// named by its dotted member path, so the config layer finds the key that
// writes it, states the relation in the key's allowed text without values
// (optim/key_registry.cc) and words a violation in that key's unit
// (optim/model_config.cc).
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pistonopt {

// A quantity made of fields: the sum of the terms and a constant, or the root
// of the sum of the terms' squares. In the SI unit of the relation's field.
struct FieldSum {
  struct Term {
    std::string path;        // dotted member path: "crank.offset_m"
    double divisor = 1.0;    // the term is the field / divisor
    bool magnitude = false;  // |field|
  };
  std::vector<Term> terms;
  double constant = 0.0;
  bool root_sum_square = false;

  // The paths of the terms.
  std::vector<std::string> paths() const;
  // "crank.crank_radius_m + |crank.offset_m|": each path as name(path), the
  // constant as number(constant).
  std::string text(const std::function<std::string(const std::string&)>& name,
                   const std::function<std::string(double)>& number) const;
};

enum class Comparison { greater, greater_equal, less, less_equal, near };

// One relation as a statement: what it constrains, against what, when.
struct FieldRelation {
  struct Bound {
    Comparison comparison = Comparison::less;
    FieldSum quantity;
  };
  std::string field;  // the field a violation is reported against
  FieldSum value;     // what is compared: the field alone, or a sum with it
  // One bound, or a lower and an upper one; empty for a predicate.
  std::vector<Bound> bounds;
  double tolerance = 0.0;  // relative, of Comparison::near
  // A predicate: the fields it reads besides `field`, and what it allows
  // without values ("a divisor of 360 deg"; may name a field as {path}).
  std::vector<std::string> reads;
  std::string rule;
  // When it applies ("with a groove"; empty: always or not worth saying) and
  // why it holds, appended to the message. Either may name a field as {path}.
  std::string condition;
  std::string note;

  bool is_predicate() const { return bounds.empty(); }
  // Every field the relation names: field, value, bounds, reads, {path}s.
  std::vector<std::string> paths() const;
  // The same statement with every path prefixed ("crank." + path).
  FieldRelation within(const std::string& prefix) const;
  // The statement without values: "in (0, piston.length_m)", "groove.
  // edge_from_skirt_m + groove.width_m < piston.length_m (the groove must not
  // reach the head end)", "in [4, 2001] with a groove (...)": each path as
  // name(path), each constant (in the SI unit of `field`) as number(constant).
  std::string text(const std::function<std::string(const std::string&)>& name,
                   const std::function<std::string(double)>& number) const;
};

// How a violation reads: the name of a field and a value of a quantity (in the
// SI unit of the relation's field) as text.
struct RelationWording {
  std::function<std::string(const std::string& path)> name;
  std::function<std::string(const FieldSum& quantity, double value)> number;
};

// A violated relation. what() is "<Owner>.<field> = <value> is invalid: ..."
// in SI; the config layer rewords it with wording() in the config's units.
class FieldRelationError : public std::invalid_argument {
 public:
  FieldRelationError(std::string owner, FieldRelation relation, double field_value, double value,
                     std::vector<double> bound_values, std::string predicate_text);

  const std::string& owner() const { return owner_; }  // "PistonModelOptions"
  const FieldRelation& relation() const { return relation_; }
  const std::string& field() const { return relation_.field; }
  double field_value() const { return field_value_; }
  double value() const { return value_; }  // the compared quantity
  // The value of each of relation().bounds, in order.
  const std::vector<double>& bound_values() const { return bound_values_; }

  // "groove.edge_from_skirt_m + groove.width_m = 0.017 " when the compared
  // value is not the field alone, else empty.
  std::string compared(const RelationWording& wording) const;
  // What is allowed: "inside (0, piston.length_m = 0.01657)", with the
  // condition and the note.
  std::string allowed(const RelationWording& wording) const;
  // The error of the enclosing struct: its owner, every path prefixed.
  FieldRelationError within(std::string owner, const std::string& prefix) const;

  // Names as paths, values as the shortest round-trip decimal.
  static RelationWording si_wording();

 private:
  std::string owner_;
  FieldRelation relation_;
  double field_value_;
  double value_;
  std::vector<double> bound_values_;
  std::string predicate_text_;  // what a predicate allows, may name {path}s
};

// One field of Options: its member path and its value as a double.
template <class Options>
struct FieldOf {
  std::string path;
  double (*get)(const Options&);
};

// FieldOf<Options>{"member.path", getter} from one mention of the member.
// clang-format off
#define PISTONOPT_FIELD(Options, member) \
  ::pistonopt::FieldOf<Options>{ \
      #member, [](const Options& o) { return static_cast<double>(o.member); }}
// clang-format on

// A FieldSum with the getters of its terms.
template <class Options>
class SumOf {
 public:
  SumOf(double constant) { statement_.constant = constant; }  // NOLINT: a constant reads as one
  SumOf(FieldOf<Options> field) : SumOf(std::move(field), 1.0, false) {}  // NOLINT: so does a field

  static SumOf half(FieldOf<Options> field) { return SumOf(std::move(field), 2.0, false); }
  static SumOf magnitude(FieldOf<Options> field) { return SumOf(std::move(field), 1.0, true); }
  static SumOf root_sum_square(FieldOf<Options> a, FieldOf<Options> b) {
    SumOf sum = SumOf(std::move(a)) + SumOf(std::move(b));
    sum.statement_.root_sum_square = true;
    return sum;
  }

  SumOf operator+(const SumOf& other) const {
    SumOf sum = *this;
    for (std::size_t i = 0; i < other.getters_.size(); ++i) {
      sum.statement_.terms.push_back(other.statement_.terms[i]);
      sum.getters_.push_back(other.getters_[i]);
    }
    sum.statement_.constant += other.statement_.constant;
    return sum;
  }
  SumOf operator-(double constant) const { return *this + SumOf(-constant); }

  double operator()(const Options& o) const {
    double total = 0.0;
    for (std::size_t i = 0; i < getters_.size(); ++i) {
      const FieldSum::Term& term = statement_.terms[i];
      double v = getters_[i](o) / term.divisor;
      if (term.magnitude) v = v < 0 ? -v : v;
      total += statement_.root_sum_square ? v * v : v;
    }
    return statement_.root_sum_square ? std::sqrt(total) : total + statement_.constant;
  }
  const FieldSum& statement() const { return statement_; }

 private:
  SumOf(FieldOf<Options> field, double divisor, bool magnitude) {
    statement_.terms.push_back({std::move(field.path), divisor, magnitude});
    getters_.push_back(field.get);
  }

  FieldSum statement_;
  std::vector<double (*)(const Options&)> getters_;
};

// A relation on Options with what evaluates it. Built in steps:
//   RelationOf<O>(F(piston.cm_from_skirt_m)).above(0.0).below(F(piston.length_m))
template <class Options>
class RelationOf {
 public:
  using Sum = SumOf<Options>;
  using Test = std::function<bool(const Options&)>;
  using Text = std::function<std::string(const Options&)>;

  explicit RelationOf(FieldOf<Options> field) : field_(field), value_(field) {
    statement_.field = field.path;
    statement_.value = value_.statement();
  }
  // A predicate on field and the fields it reads: rule says what is allowed
  // without values, holds(o) tests it, else allowed(o) says what is allowed
  // with the values of o (both in no particular unit; either may name {path}s).
  static RelationOf predicate(FieldOf<Options> field, std::vector<FieldOf<Options>> reads,
                              std::string rule, Test holds, Text allowed) {
    RelationOf r(std::move(field));
    for (const auto& read : reads) r.statement_.reads.push_back(read.path);
    r.statement_.rule = std::move(rule);
    r.holds_ = std::move(holds);
    r.allowed_ = std::move(allowed);
    return r;
  }

  // Compare this sum (which contains the field) instead of the field alone.
  RelationOf& compared(Sum value) {
    value_ = std::move(value);
    statement_.value = value_.statement();
    return *this;
  }
  RelationOf& above(Sum b) { return bound(Comparison::greater, std::move(b)); }
  RelationOf& at_least(Sum b) { return bound(Comparison::greater_equal, std::move(b)); }
  RelationOf& below(Sum b) { return bound(Comparison::less, std::move(b)); }
  RelationOf& at_most(Sum b) { return bound(Comparison::less_equal, std::move(b)); }
  RelationOf& near(Sum b, double tolerance) {
    statement_.tolerance = tolerance;
    return bound(Comparison::near, std::move(b));
  }
  RelationOf& when(std::string text, Test applies) {
    statement_.condition = std::move(text);
    applies_ = std::move(applies);
    return *this;
  }
  RelationOf& because(std::string note) {
    statement_.note = std::move(note);
    return *this;
  }

  const FieldRelation& statement() const { return statement_; }
  bool applies(const Options& o) const { return !applies_ || applies_(o); }

  // Throws FieldRelationError (owner: "SliderCrankOptions", ...) unless the
  // relation holds or does not apply. A NaN anywhere fails.
  void check(const Options& o, const std::string& owner) const {
    if (!applies(o)) return;
    const double value = value_(o);
    if (holds_) {
      if (!holds_(o))
        throw FieldRelationError(owner, statement_, field_.get(o), value, {}, allowed_(o));
      return;
    }
    std::vector<double> bounds;
    bool ok = true;
    for (std::size_t i = 0; i < sums_.size(); ++i) {
      const double b = sums_[i](o);
      bounds.push_back(b);
      switch (statement_.bounds[i].comparison) {
        case Comparison::greater:
          ok = ok && value > b;
          break;
        case Comparison::greater_equal:
          ok = ok && value >= b;
          break;
        case Comparison::less:
          ok = ok && value < b;
          break;
        case Comparison::less_equal:
          ok = ok && value <= b;
          break;
        case Comparison::near:
          ok = ok && std::abs(value - b) <= statement_.tolerance * b;
          break;
      }
    }
    if (!ok) throw FieldRelationError(owner, statement_, field_.get(o), value, bounds, {});
  }

 private:
  RelationOf& bound(Comparison comparison, Sum b) {
    statement_.bounds.push_back({comparison, b.statement()});
    sums_.push_back(std::move(b));
    return *this;
  }

  FieldOf<Options> field_;
  Sum value_;
  std::vector<Sum> sums_;
  FieldRelation statement_;
  Test applies_, holds_;
  Text allowed_;
};

// Checks every relation of a table in order; the first violated one throws.
template <class Options>
void check_relations(const std::vector<RelationOf<Options>>& relations, const Options& o,
                     const std::string& owner) {
  for (const auto& relation : relations) relation.check(o, owner);
}

}  // namespace pistonopt
