// A tiny, safe expression language for combining effect layers
// (`compose --expr "(direct + indirect) * ao"`): numbers, layer names,
// + - * /, unary minus and parentheses, with the usual precedence and left
// associativity. Parsed by recursive descent into a small tree; never
// handed to an interpreter.
//
//   expression := term   (('+' | '-') term)*
//   term       := factor (('*' | '/') factor)*
//   factor     := ('-' | '+') factor | NUMBER | NAME | '(' expression ')'
//
// NUMBER is a decimal literal (`2`, `0.5`, `.5`, `1e-3`); NAME is
// [A-Za-z_][A-Za-z0-9_]*. Division by zero yields 0, so that a texel where
// a divisor layer is black stays finite (EXR files of the suite hold no NaN
// or infinity).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace lm::compose {

class Expression {
 public:
  /// Parses `text`. Throws lm::Error("--expr: <problem> at column <c> in \"<text>\"")
  /// for a syntax error or, when `known_names` is non-empty, a name not in it.
  static Expression parse(const std::string& text, const std::vector<std::string>& known_names = {});

  /// The distinct names the expression uses, in order of first appearance.
  const std::vector<std::string>& names() const { return names_; }

  /// Value for `values[k]` = value of names()[k].
  double evaluate(const std::vector<double>& values) const;

  /// The expression fully parenthesised, e.g. "((direct + indirect) * ao)".
  std::string to_string() const;

  const std::string& text() const { return text_; }

  struct Node;  // the parse tree (expression.cpp)

 private:
  std::string text_;
  std::vector<std::string> names_;
  std::shared_ptr<const Node> root_;
};

}  // namespace lm::compose
