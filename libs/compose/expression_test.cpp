#include "compose/expression.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/random.h"
#include "core/test_scratch.h"

namespace lm::compose {
namespace {

double eval(const std::string& text, const std::vector<double>& values = {}) {
  return Expression::parse(text).evaluate(values);
}

std::string parse_error(const std::string& text, const std::vector<std::string>& known = {}) {
  try {
    Expression::parse(text, known);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(Expression, MultiplicationBindsTighterThanAddition) {
  EXPECT_DOUBLE_EQ(eval("1 + 2 * 3"), 1 + 2 * 3);
  EXPECT_DOUBLE_EQ(eval("(1 + 2) * 3"), (1 + 2) * 3);
  EXPECT_DOUBLE_EQ(eval("8 - 6 / 2"), 8 - 6 / 2.0);
  EXPECT_DOUBLE_EQ(eval("2*3+4*5"), 2 * 3 + 4 * 5);
}

TEST(Expression, SameLevelOperatorsAssociateLeft) {
  EXPECT_DOUBLE_EQ(eval("2 - 3 - 4"), (2 - 3) - 4);
  EXPECT_DOUBLE_EQ(eval("8 / 4 / 2"), (8 / 4.0) / 2);
  EXPECT_DOUBLE_EQ(eval("8 / 4 * 2"), (8 / 4.0) * 2);
  EXPECT_EQ(Expression::parse("a - b + c").to_string(), "((a - b) + c)");
}

TEST(Expression, UnaryMinusAppliesToTheFactor) {
  EXPECT_DOUBLE_EQ(eval("-2 * 3"), -6);
  EXPECT_DOUBLE_EQ(eval("-(1 + 2)"), -3);
  EXPECT_DOUBLE_EQ(eval("2 * -3"), -6);
  EXPECT_DOUBLE_EQ(eval("--2"), 2);
  EXPECT_DOUBLE_EQ(eval("+2 - -1"), 3);
}

TEST(Expression, NumbersInEveryDecimalForm) {
  EXPECT_DOUBLE_EQ(eval("0.5"), 0.5);
  EXPECT_DOUBLE_EQ(eval(".25"), 0.25);
  EXPECT_DOUBLE_EQ(eval("3."), 3.0);
  EXPECT_DOUBLE_EQ(eval("1e-3"), 1e-3);
  EXPECT_DOUBLE_EQ(eval("2.5E+2"), 250.0);
}

TEST(Expression, NamesAreBoundInOrderOfFirstUse) {
  const Expression e = Expression::parse("(direct + indirect) * ao + direct");
  ASSERT_EQ(e.names(), (std::vector<std::string>{"direct", "indirect", "ao"}));
  EXPECT_DOUBLE_EQ(e.evaluate({10, 4, 0.5}), (10 + 4) * 0.5 + 10);
  EXPECT_EQ(e.to_string(), "(((direct + indirect) * ao) + direct)");
}

TEST(Expression, DivisionByZeroGivesZero) {
  EXPECT_EQ(eval("1 / 0"), 0.0);
  EXPECT_EQ(eval("a / b", {3, 0}), 0.0);
  EXPECT_DOUBLE_EQ(eval("1 + 4 / (2 - 2)"), 1.0);
}

TEST(Expression, SyntaxErrorsNameTheOptionAndColumn) {
  EXPECT_EQ(parse_error(""), "--expr: empty expression at column 1 in \"\"");
  EXPECT_EQ(parse_error("1 +"), "--expr: unexpected end of expression at column 4 in \"1 +\"");
  EXPECT_EQ(parse_error("(1 + 2"), "--expr: missing ')' at column 7 in \"(1 + 2\"");
  EXPECT_EQ(parse_error("1 + 2)"), "--expr: unbalanced ')' at column 6 in \"1 + 2)\"");
  EXPECT_EQ(parse_error("a b"), "--expr: unexpected 'b' at column 3 in \"a b\"");
  EXPECT_EQ(parse_error("2 ^ 3"), "--expr: unexpected '^' at column 3 in \"2 ^ 3\"");
  EXPECT_NE(parse_error("1.2.3").find("malformed number"), std::string::npos);
  EXPECT_NE(parse_error("1e").find("malformed number exponent"), std::string::npos);
  EXPECT_NE(parse_error("2ao").find("malformed number"), std::string::npos);
  EXPECT_NE(parse_error("()").find("unexpected ')'"), std::string::npos);
  EXPECT_NE(parse_error("*2").find("unexpected '*'"), std::string::npos);
}

TEST(Expression, UnknownLayerIsAnErrorListingTheGivenOnes) {
  EXPECT_EQ(parse_error("direct * occlusion", {"direct", "ao"}),
            "--expr: unknown layer \"occlusion\" (given: direct, ao) at column 10 in \"direct * occlusion\"");
  EXPECT_EQ(parse_error("direct * ao", {"direct", "ao"}), "");
}

TEST(Expression, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '(') + "1" + std::string(100000, ')');
  EXPECT_NE(parse_error(deep).find("nested too deeply"), std::string::npos);
  const std::string minus(100000, '-');
  EXPECT_NE(parse_error(minus + "1").find("nested too deeply"), std::string::npos);
}

// Random expression over numbers and three names, fully random shape.
std::string random_expression(Rng& rng, int depth) {
  const double pick = rng.uniform();
  if (depth == 0 || pick < 0.25) {
    if (rng.uniform() < 0.5) return std::string(1, "abc"[rng.next_u64() % 3]);
    return std::to_string(rng.next_u64() % 10);
  }
  if (pick < 0.35) return "-" + random_expression(rng, depth - 1);
  if (pick < 0.5) return "(" + random_expression(rng, depth - 1) + ")";
  const char op = "+-*/"[rng.next_u64() % 4];
  return random_expression(rng, depth - 1) + " " + op + " " + random_expression(rng, depth - 1);
}

// Python's own parser (ast) decides precedence and associativity; its
// evaluator mirrors our one documented choice, x / 0 = 0.
TEST(Expression, AgreesWithPythonsParserOnRandomExpressions) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 missing";
  const lm::testing::ScratchDir dir;
  Rng rng(7, 0);
  std::vector<std::string> expressions;
  {
    std::ofstream out(dir / "expressions.txt");
    for (int i = 0; i < 400; ++i) {
      expressions.push_back(random_expression(rng, 5));
      out << expressions.back() << "\n";
    }
  }
  {
    std::ofstream script(dir / "eval.py");
    script << "import ast, sys\n"
              "env = {'a': 1.5, 'b': 0.25, 'c': 3.0}\n"
              "def ev(n):\n"
              "    if isinstance(n, ast.Expression): return ev(n.body)\n"
              "    if isinstance(n, ast.Constant): return float(n.value)\n"
              "    if isinstance(n, ast.Name): return env[n.id]\n"
              "    if isinstance(n, ast.UnaryOp): return -ev(n.operand)\n"
              "    l, r = ev(n.left), ev(n.right)\n"
              "    if isinstance(n.op, ast.Add): return l + r\n"
              "    if isinstance(n.op, ast.Sub): return l - r\n"
              "    if isinstance(n.op, ast.Mult): return l * r\n"
              "    return 0.0 if r == 0.0 else l / r\n"
              "for line in open(sys.argv[1]):\n"
              "    print(repr(ev(ast.parse(line.strip(), mode='eval'))))\n";
  }
  const std::string command = "/usr/bin/python3 " + (dir / "eval.py").string() + " " +
                              (dir / "expressions.txt").string() + " > " + (dir / "values.txt").string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream values(dir / "values.txt");
  for (const std::string& text : expressions) {
    double expected = 0.0;
    ASSERT_TRUE(values >> expected) << text;
    const Expression e = Expression::parse(text);
    std::vector<double> bound;
    for (const std::string& name : e.names()) bound.push_back(name == "a" ? 1.5 : name == "b" ? 0.25 : 3.0);
    EXPECT_NEAR(e.evaluate(bound), expected, 1e-9 * (1 + std::abs(expected))) << text;
  }
}

}  // namespace
}  // namespace lm::compose
