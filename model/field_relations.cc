#include "model/field_relations.h"

#include "model/number_format.h"

namespace pistonopt {
namespace {

using Name = std::function<std::string(const std::string&)>;

// Every "{path}" in text as name(path).
std::string substitute(const std::string& text, const Name& name) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = text.find('{', at);
    const std::size_t close = open == std::string::npos ? open : text.find('}', open);
    if (close == std::string::npos) break;
    out += text.substr(at, open - at) + name(text.substr(open + 1, close - open - 1));
    at = close + 1;
  }
  return out + text.substr(at);
}

// The {path}s of a text.
std::vector<std::string> braced_paths(const std::string& text) {
  std::vector<std::string> paths;
  (void)substitute(text, [&](const std::string& path) {
    paths.push_back(path);
    return std::string();
  });
  return paths;
}

bool is_field_alone(const FieldSum& value, const std::string& field) {
  return value.terms.size() == 1 && value.terms[0].path == field && value.terms[0].divisor == 1.0 &&
         !value.terms[0].magnitude && value.constant == 0.0 && !value.root_sum_square;
}

// "piston.length_m = 0.01657", or "0" for a constant.
std::string operand(const FieldSum& quantity, double value, const RelationWording& wording) {
  const std::string number = wording.number(quantity, value);
  if (quantity.terms.empty()) return number;
  const auto constant = [&](double c) { return wording.number(FieldSum{}, c); };
  return quantity.text(wording.name, constant) + " = " + number;
}

bool is_lower(Comparison c) { return c == Comparison::greater || c == Comparison::greater_equal; }
bool is_upper(Comparison c) { return c == Comparison::less || c == Comparison::less_equal; }

const char* symbol(Comparison c) {
  switch (c) {
    case Comparison::greater:
      return ">";
    case Comparison::greater_equal:
      return ">=";
    case Comparison::less:
      return "<";
    case Comparison::less_equal:
      return "<=";
    case Comparison::near:
      return "~";
  }
  return "?";
}

std::string compared_text(const FieldRelation& relation, double value,
                          const RelationWording& wording) {
  if (is_field_alone(relation.value, relation.field)) return {};
  return operand(relation.value, value, wording) + " ";
}

// What a relation allows: its bounds, each as side(i) ("inside (a, b)" when
// both are open and inside_word, else "in (a, b)"), or a predicate's text, then
// the condition and the note.
std::string allowed_text(const FieldRelation& relation,
                         const std::function<std::string(std::size_t)>& side,
                         const std::string& predicate_text, const Name& name, bool inside_word) {
  std::string text;
  const auto& bounds = relation.bounds;
  if (relation.is_predicate()) {
    text = substitute(predicate_text, name);
  } else if (bounds.size() == 2 && is_lower(bounds[0].comparison) &&
             is_upper(bounds[1].comparison)) {
    const bool open_lower = bounds[0].comparison == Comparison::greater;
    const bool open_upper = bounds[1].comparison == Comparison::less;
    text = std::string(open_lower && open_upper && inside_word ? "inside " : "in ") +
           (open_lower ? "(" : "[") + side(0) + ", " + side(1) + (open_upper ? ")" : "]");
  } else {
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      if (i > 0) text += " and ";
      if (bounds[i].comparison == Comparison::near) {
        text += side(i) + " within " + shortest(100.0 * relation.tolerance) + " %";
      } else {
        text += std::string(symbol(bounds[i].comparison)) + " " + side(i);
      }
    }
  }
  for (const std::string* extra : {&relation.condition, &relation.note}) {
    if (extra->empty()) continue;
    text += ' ';
    text += substitute(*extra, name);
  }
  return text;
}

// The same with the values of a violation: "inside (0, piston.length_m = 0.01657)".
std::string allowed_text(const FieldRelation& relation, const std::vector<double>& bound_values,
                         const std::string& predicate_text, const RelationWording& wording) {
  const auto side = [&](std::size_t i) {
    return operand(relation.bounds[i].quantity, bound_values[i], wording);
  };
  return allowed_text(relation, side, predicate_text, wording.name, true);
}

std::string si_message(const std::string& owner, const FieldRelation& relation, double field_value,
                       double value, const std::vector<double>& bound_values,
                       const std::string& predicate_text) {
  const RelationWording si = FieldRelationError::si_wording();
  return owner + "." + relation.field + " = " + shortest(field_value) +
         " is invalid: " + compared_text(relation, value, si) + "must be " +
         allowed_text(relation, bound_values, predicate_text, si);
}

}  // namespace

std::vector<std::string> FieldSum::paths() const {
  std::vector<std::string> out;
  for (const auto& term : terms) out.push_back(term.path);
  return out;
}

std::string FieldSum::text(const Name& name,
                           const std::function<std::string(double)>& number) const {
  if (terms.empty()) return number(constant);
  std::string out;
  for (const auto& term : terms) {
    if (!out.empty()) out += " + ";
    const char* bar = term.magnitude ? "|" : "";
    out += bar;
    out += name(term.path);
    out += bar;
    if (term.divisor != 1.0) out += " / " + shortest(term.divisor);
    if (root_sum_square) out += "^2";
  }
  if (root_sum_square) return "sqrt(" + out + ")";
  if (constant != 0.0) out += (constant < 0 ? " - " : " + ") + number(std::abs(constant));
  return out;
}

std::vector<std::string> FieldRelation::paths() const {
  std::vector<std::string> out{field};
  const auto add = [&](const std::vector<std::string>& more) {
    out.insert(out.end(), more.begin(), more.end());
  };
  add(value.paths());
  for (const auto& bound : bounds) add(bound.quantity.paths());
  add(reads);
  add(braced_paths(rule));
  add(braced_paths(condition));
  add(braced_paths(note));
  return out;
}

FieldRelation FieldRelation::within(const std::string& prefix) const {
  FieldRelation r = *this;
  const Name prefixed = [&](const std::string& path) { return "{" + prefix + path + "}"; };
  r.field = prefix + field;
  for (auto& term : r.value.terms) term.path = prefix + term.path;
  for (auto& bound : r.bounds) {
    for (auto& term : bound.quantity.terms) term.path = prefix + term.path;
  }
  for (auto& read : r.reads) read = prefix + read;
  r.rule = substitute(rule, prefixed);
  r.condition = substitute(condition, prefixed);
  r.note = substitute(note, prefixed);
  return r;
}

std::string FieldRelation::text(const Name& name,
                                const std::function<std::string(double)>& number) const {
  const auto side = [&](std::size_t i) { return bounds[i].quantity.text(name, number); };
  const std::string compared = is_field_alone(value, field) ? "" : value.text(name, number) + " ";
  return compared + allowed_text(*this, side, rule, name, false);
}

FieldRelationError::FieldRelationError(std::string owner, FieldRelation relation,
                                       double field_value, double value,
                                       std::vector<double> bound_values, std::string predicate_text)
    : std::invalid_argument(
          si_message(owner, relation, field_value, value, bound_values, predicate_text)),
      owner_(std::move(owner)),
      relation_(std::move(relation)),
      field_value_(field_value),
      value_(value),
      bound_values_(std::move(bound_values)),
      predicate_text_(std::move(predicate_text)) {}

std::string FieldRelationError::compared(const RelationWording& wording) const {
  return compared_text(relation_, value_, wording);
}

std::string FieldRelationError::allowed(const RelationWording& wording) const {
  return allowed_text(relation_, bound_values_, predicate_text_, wording);
}

FieldRelationError FieldRelationError::within(std::string owner, const std::string& prefix) const {
  const Name prefixed = [&](const std::string& path) { return "{" + prefix + path + "}"; };
  return FieldRelationError(std::move(owner), relation_.within(prefix), field_value_, value_,
                            bound_values_, substitute(predicate_text_, prefixed));
}

RelationWording FieldRelationError::si_wording() {
  return {[](const std::string& path) { return path; },
          [](const FieldSum&, double value) { return shortest(value); }};
}

}  // namespace pistonopt
