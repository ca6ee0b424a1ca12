#include "compose/expression.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace lm::compose {

struct Expression::Node {
  enum class Kind { Number, Name, Negate, Add, Subtract, Multiply, Divide };
  Kind kind = Kind::Number;
  double number = 0.0;  // Number
  int name = -1;        // Name: index into names_
  std::shared_ptr<const Node> left, right;  // right only for binary operators
};

namespace {

using Node = Expression::Node;
using NodePtr = std::shared_ptr<const Node>;

NodePtr make_binary(Node::Kind kind, NodePtr left, NodePtr right) {
  auto node = std::make_shared<Node>();
  node->kind = kind;
  node->left = std::move(left);
  node->right = std::move(right);
  return node;
}

// One parser per call of Expression::parse; `pos_` walks `text_`.
class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& known, std::vector<std::string>& names)
      : text_(text), known_(known), names_(names) {}

  NodePtr parse_all() {
    skip_space();
    if (pos_ == text_.size()) fail("empty expression");
    NodePtr root = expression();
    skip_space();
    if (pos_ != text_.size()) {
      if (text_[pos_] == ')') fail("unbalanced ')'");
      fail(std::string("unexpected '") + text_[pos_] + "'");
    }
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw Error("--expr", problem + " at column " + std::to_string(pos_ + 1) + " in \"" + text_ + "\"");
  }

  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }

  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  NodePtr expression() {
    NodePtr left = term();
    for (;;) {
      if (accept('+')) left = make_binary(Node::Kind::Add, left, term());
      else if (accept('-')) left = make_binary(Node::Kind::Subtract, left, term());
      else return left;
    }
  }

  NodePtr term() {
    NodePtr left = factor();
    for (;;) {
      if (accept('*')) left = make_binary(Node::Kind::Multiply, left, factor());
      else if (accept('/')) left = make_binary(Node::Kind::Divide, left, factor());
      else return left;
    }
  }

  NodePtr factor() {
    if (++depth_ > kMaxDepth) fail("expression nested too deeply");
    NodePtr result = primary();
    --depth_;
    return result;
  }

  NodePtr primary() {
    if (accept('-')) return make_binary(Node::Kind::Negate, factor(), nullptr);
    if (accept('+')) return factor();
    if (accept('(')) {
      NodePtr inner = expression();
      if (!accept(')')) fail(pos_ == text_.size() ? "missing ')'" : "expected ')'");
      return inner;
    }
    skip_space();
    if (pos_ == text_.size()) fail("unexpected end of expression");
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail(std::string("unexpected '") + c + "'");
  }

  NodePtr number() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '.') ++pos_;
    while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    const bool has_digits = std::any_of(text_.begin() + long(start), text_.begin() + long(pos_),
                                        [](char d) { return std::isdigit(static_cast<unsigned char>(d)); });
    if (!has_digits) fail("malformed number");
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (pos_ == text_.size() || !std::isdigit(static_cast<unsigned char>(text_[pos_])))
        fail("malformed number exponent");
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    if (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.'))
      fail("malformed number");
    auto node = std::make_shared<Node>();
    node->kind = Node::Kind::Number;
    node->number = std::strtod(text_.substr(start, pos_ - start).c_str(), nullptr);
    return node;
  }

  NodePtr name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    const std::string word = text_.substr(start, pos_ - start);
    if (!known_.empty() && std::find(known_.begin(), known_.end(), word) == known_.end()) {
      pos_ = start;
      std::string list;
      for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
      fail("unknown layer \"" + word + "\" (given: " + list + ")");
    }
    auto it = std::find(names_.begin(), names_.end(), word);
    if (it == names_.end()) it = names_.insert(names_.end(), word);
    auto node = std::make_shared<Node>();
    node->kind = Node::Kind::Name;
    node->name = int(it - names_.begin());
    return node;
  }

  static constexpr int kMaxDepth = 200;  // bounds the recursion on hostile input
  const std::string& text_;
  const std::vector<std::string>& known_;
  std::vector<std::string>& names_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

double evaluate_node(const Node& node, const std::vector<double>& values) {
  switch (node.kind) {
    case Node::Kind::Number: return node.number;
    case Node::Kind::Name: return values[std::size_t(node.name)];
    case Node::Kind::Negate: return -evaluate_node(*node.left, values);
    case Node::Kind::Add: return evaluate_node(*node.left, values) + evaluate_node(*node.right, values);
    case Node::Kind::Subtract: return evaluate_node(*node.left, values) - evaluate_node(*node.right, values);
    case Node::Kind::Multiply: return evaluate_node(*node.left, values) * evaluate_node(*node.right, values);
    case Node::Kind::Divide: {
      const double divisor = evaluate_node(*node.right, values);
      return divisor == 0.0 ? 0.0 : evaluate_node(*node.left, values) / divisor;
    }
  }
  return 0.0;
}

std::string node_string(const Node& node, const std::vector<std::string>& names) {
  auto binary = [&](const char* op) {
    return "(" + node_string(*node.left, names) + " " + op + " " + node_string(*node.right, names) + ")";
  };
  switch (node.kind) {
    case Node::Kind::Number: {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.15g", node.number);
      return buffer;
    }
    case Node::Kind::Name: return names[std::size_t(node.name)];
    case Node::Kind::Negate: return "(-" + node_string(*node.left, names) + ")";
    case Node::Kind::Add: return binary("+");
    case Node::Kind::Subtract: return binary("-");
    case Node::Kind::Multiply: return binary("*");
    case Node::Kind::Divide: return binary("/");
  }
  return {};
}

}  // namespace

Expression Expression::parse(const std::string& text, const std::vector<std::string>& known_names) {
  Expression result;
  result.text_ = text;
  Parser parser(text, known_names, result.names_);
  result.root_ = parser.parse_all();
  return result;
}

double Expression::evaluate(const std::vector<double>& values) const {
  return root_ ? evaluate_node(*root_, values) : 0.0;
}

std::string Expression::to_string() const { return root_ ? node_string(*root_, names_) : std::string(); }

}  // namespace lm::compose
