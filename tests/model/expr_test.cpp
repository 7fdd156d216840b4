// SPDX-License-Identifier: MIT
// Expr: formula nodes, evaluation of every operation, parameters, equality and printing.
#include "frep/model/expr.hpp"
#include "frep/model/formula.hpp"
#include "frep/model/shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace frep::model {
namespace {

using namespace vars;

double at(const Expr& e, double x0 = 0, double y0 = 0, double z0 = 0) {
  return evaluate(e, x0, y0, z0);
}

TEST(Expr, ConstantVariableAndParameterNodes) {
  const Expr c(2.5);
  EXPECT_EQ(c.op(), ExprOp::Const);
  EXPECT_EQ(c.value(), 2.5);
  EXPECT_EQ(c.arity(), 0);
  EXPECT_EQ(x.op(), ExprOp::Var);
  EXPECT_EQ(x.variable(), Var::X);
  EXPECT_EQ(z.variable(), Var::Z);
  EXPECT_EQ(v.variable(), Var::V);
  const Expr r = param("r", 10);
  EXPECT_EQ(r.op(), ExprOp::Param);
  EXPECT_EQ(r.name(), "r");
  EXPECT_EQ(r.value(), 10);
  EXPECT_TRUE(Expr(1.0).name().empty());
  const Expr q = Expr::param("q", -1);
  EXPECT_EQ(q.name(), "q");
  EXPECT_EQ(q.value(), -1);
}

TEST(Expr, OperatorsBuildNodes) {
  const Expr e = x + y;
  EXPECT_EQ(e.op(), ExprOp::Add);
  EXPECT_EQ(e.arity(), 2);
  EXPECT_EQ(e.arg(0).variable(), Var::X);
  EXPECT_EQ(e.arg(1).variable(), Var::Y);
  EXPECT_EQ((x - y).op(), ExprOp::Sub);
  EXPECT_EQ((x * y).op(), ExprOp::Mul);
  EXPECT_EQ((x / y).op(), ExprOp::Div);
  EXPECT_EQ((-x).op(), ExprOp::Neg);
  EXPECT_EQ((-x).arity(), 1);
  EXPECT_EQ(sqrt(x).op(), ExprOp::Sqrt);
  EXPECT_EQ(atan2(y, x).op(), ExprOp::Atan2);
  EXPECT_EQ(atan2(y, x).arg(0).variable(), Var::Y);
  EXPECT_EQ(mod(x, y).op(), ExprOp::Mod);
  EXPECT_EQ(Expr::unary(ExprOp::Cos, x).op(), ExprOp::Cos);
  EXPECT_EQ(Expr::binary(ExprOp::Pow, x, 2).op(), ExprOp::Pow);
}

TEST(Expr, CopiesShareTheNode) {
  const Expr e = sin(x) * y;
  const Expr copy = e;
  EXPECT_EQ(copy.id(), e.id());
  const Expr f = e + e;
  EXPECT_EQ(f.arg(0).id(), f.arg(1).id());
}

TEST(Expr, FixedOperationNumbers) {
  // Saved files rely on these numbers.
  EXPECT_EQ(static_cast<int>(ExprOp::Const), 0);
  EXPECT_EQ(static_cast<int>(ExprOp::Var), 1);
  EXPECT_EQ(static_cast<int>(ExprOp::Param), 2);
  EXPECT_EQ(static_cast<int>(ExprOp::Neg), 10);
  EXPECT_EQ(static_cast<int>(ExprOp::Sign), 25);
  EXPECT_EQ(static_cast<int>(ExprOp::Add), 40);
  EXPECT_EQ(static_cast<int>(ExprOp::Mod), 48);
}

TEST(Evaluate, Arithmetic) {
  EXPECT_DOUBLE_EQ(at(x * x + y * 2 - z, 1, 2, 3), 2);
  EXPECT_DOUBLE_EQ(at(x / y, 1, 4), 0.25);
  EXPECT_DOUBLE_EQ(at(-x, 3), -3);
  EXPECT_DOUBLE_EQ(at(2 * x + 1, 5), 11);  // constants convert implicitly
  EXPECT_DOUBLE_EQ(at(x - 1 - 1, 5), 3);   // left to right
  EXPECT_DOUBLE_EQ(at(Expr(7)), 7);
}

TEST(Evaluate, UnaryFunctions) {
  struct Case {
    Expr e;
    double arg, expected;
  };
  const std::vector<Case> cases = {
      {abs(x), -2.5, 2.5},
      {sqrt(x), 6.25, 2.5},
      {square(x), -3, 9},
      {sin(x), 0.7, std::sin(0.7)},
      {cos(x), 0.7, std::cos(0.7)},
      {tan(x), 0.7, std::tan(0.7)},
      {asin(x), 0.3, std::asin(0.3)},
      {acos(x), 0.3, std::acos(0.3)},
      {atan(x), 2, std::atan(2.0)},
      {exp(x), 1.5, std::exp(1.5)},
      {log(x), 1.5, std::log(1.5)},
      {floor(x), -1.5, -2},
      {floor(x), 2.7, 2},
      {ceil(x), -1.5, -1},
      {ceil(x), 2.2, 3},
      {round(x), 2.4, 2},
      {round(x), -2.6, -3},
      {sign(x), -4, -1},
      {sign(x), 0, 0},
      {sign(x), 0.1, 1},
  };
  for (const auto& c : cases) EXPECT_DOUBLE_EQ(at(c.e, c.arg), c.expected) << to_string(c.e);
}

TEST(Evaluate, BinaryFunctions) {
  EXPECT_DOUBLE_EQ(at(pow(x, y), 2, 10), 1024);
  EXPECT_DOUBLE_EQ(at(pow(x, 3), -2), -8);
  EXPECT_DOUBLE_EQ(at(pow(x, 0.5), 9), 3);
  EXPECT_DOUBLE_EQ(at(min(x, y), 3, -1), -1);
  EXPECT_DOUBLE_EQ(at(max(x, y), 3, -1), 3);
  // atan2 takes (y, x): the angle of the point (x, y).
  EXPECT_DOUBLE_EQ(at(atan2(y, x), 0, 1), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(at(atan2(y, x), -1, 0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(at(atan2(y, x), 1, 1), std::numbers::pi / 4);
}

TEST(Evaluate, ModIsFloored) {
  // a - b floor(a / b): the result takes the sign of b.
  EXPECT_DOUBLE_EQ(at(mod(x, y), 7, 3), 1);
  EXPECT_DOUBLE_EQ(at(mod(x, y), -1, 3), 2);
  EXPECT_DOUBLE_EQ(at(mod(x, y), -7, 3), 2);
  EXPECT_DOUBLE_EQ(at(mod(x, y), 7, -3), -2);
  EXPECT_DOUBLE_EQ(at(mod(x, y), 5.5, 2), 1.5);
  EXPECT_DOUBLE_EQ(at(mod(x, y), 6, 3), 0);
}

TEST(Evaluate, ParametricVariablesReadFirstTwoArguments) {
  EXPECT_DOUBLE_EQ(evaluate(10 * u + v, 2, 3, 0), 23);
  EXPECT_DOUBLE_EQ(evaluate(u * v, -2, 4, 100), -8);
}

TEST(Evaluate, ParametersUseTheirCurrentValue) {
  const Expr e = sqrt(x * x + y * y + z * z) - param("r", 2);
  EXPECT_DOUBLE_EQ(evaluate(e, 0, 0, 5), 3);
  const Expr bound = bind_params(e, {{"r", 4}});
  EXPECT_DOUBLE_EQ(evaluate(bound, 0, 0, 5), 1);
  EXPECT_DOUBLE_EQ(evaluate(e, 0, 0, 5), 3);  // the original is unchanged
}

TEST(BindParams, ReplacesOnlyNamedOnes) {
  const Expr e = param("a", 1) * x + param("b", 2);
  const Expr f = bind_params(e, {{"b", 5}, {"unused", 9}});
  EXPECT_DOUBLE_EQ(evaluate(f, 3, 0, 0), 1 * 3 + 5);
  const Expr g = bind_params(e, {});
  EXPECT_TRUE(equal(g, e));
  // A parameter used twice gets the new value at both uses.
  const Expr r = param("r", 1);
  const Expr twice = bind_params(r * r + r, {{"r", 3}});
  EXPECT_DOUBLE_EQ(evaluate(twice, 0, 0, 0), 12);
}

TEST(UsesVariable, FindsVariablesAnywhere) {
  const Expr e = sin(x) + pow(2, max(z, 1));
  EXPECT_TRUE(uses_variable(e, Var::X));
  EXPECT_FALSE(uses_variable(e, Var::Y));
  EXPECT_TRUE(uses_variable(e, Var::Z));
  EXPECT_FALSE(uses_variable(e, Var::U));
  EXPECT_TRUE(uses_variable(cos(u) * v, Var::V));
  EXPECT_FALSE(uses_variable(Expr(3) + param("p", 1), Var::X));
}

TEST(Equal, IsStructural) {
  EXPECT_TRUE(equal(x * x + 1, x * x + 1));
  EXPECT_FALSE(equal(x * x + 1, x * x + 2));
  EXPECT_FALSE(equal(x * y, y * x));
  EXPECT_FALSE(equal(x - y, x + y));
  EXPECT_FALSE(equal(sin(x), cos(x)));
  EXPECT_TRUE(equal(param("r", 1) * x, param("r", 1) * x));
  EXPECT_FALSE(equal(param("r", 1), param("s", 1)));
  EXPECT_FALSE(equal(param("r", 1), param("r", 2)));
  EXPECT_FALSE(equal(param("r", 1), Expr(1)));
  EXPECT_FALSE(equal(x, u));
}

TEST(ToString, PrintsFunctionsVariablesAndParameterNames) {
  const std::string s = to_string(sqrt(x * x + y * y) - param("radius", 3));
  EXPECT_NE(s.find("sqrt"), std::string::npos) << s;
  EXPECT_NE(s.find("x"), std::string::npos) << s;
  EXPECT_NE(s.find("y"), std::string::npos) << s;
  EXPECT_NE(s.find("radius"), std::string::npos) << s;
  EXPECT_NE(to_string(atan2(y, x)).find("atan2"), std::string::npos);
  EXPECT_NE(to_string(Expr(2.5) * z).find("2.5"), std::string::npos);
  // Different formulas print differently.
  EXPECT_NE(to_string(x - (y - z)), to_string((x - y) - z));
  EXPECT_NE(to_string(x * (y + z)), to_string(x * y + z));
}

}  // namespace
}  // namespace frep::model

// Formulas share subterms: walks must visit each node once, or this DAG of 80 nodes (a tree of
// 2^40) would never finish.
TEST(Expr, WalksOfSharedSubtermsAreLinear) {
  using namespace frep::model;
  Expr e = vars::x + param("k", 0.5);
  for (int i = 0; i < 40; ++i) e = e * e + 1;
  EXPECT_TRUE(uses_variable(e, Var::X));
  EXPECT_FALSE(uses_variable(e, Var::Z));
  EXPECT_TRUE(equal(e, bind_params(e, {})));
  EXPECT_EQ(evaluate(e, -0.5, 0, 0), evaluate(e, -0.5, 0, 0));
  const Shape s = implicit(e - 1e300);
  EXPECT_EQ(formula_params(s).at("k"), 0.5);
  EXPECT_TRUE(equal(s, bind_params(s, {{"k", 0.5}})));
}
