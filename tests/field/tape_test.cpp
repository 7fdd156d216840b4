// SPDX-License-Identifier: MIT
// Compiling shapes to tapes: formulas in x, y, z and u, v, constant folding, shared
// subexpressions, the dump and the opcode table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "frep/field.hpp"
#include "frep/model.hpp"
#include "util/field_checks.hpp"
#include "util/shapes.hpp"

namespace frep {
namespace {

using namespace model;
using test::Random;
using test::str;

// ---------------------------------------------------------------------------------------------
// Tapes.

TEST(Compile, FormulaInXYZ) {
  using namespace model::vars;
  const Expr e = x * x - 2 * y + sin(z);
  field::PointEvaluator f(field::compile(e));
  Random rng;
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = rng.point(test::cube_region(3));
    EXPECT_NEAR(f.eval(p), evaluate(e, p.x(), p.y(), p.z()), 1e-12) << str(p);
  }
}

TEST(Compile, FormulaInUVReadsXAndY) {
  using namespace model::vars;
  field::PointEvaluator f(field::compile(10 * u + v, true));
  EXPECT_DOUBLE_EQ(f.eval(2, 3, 99), 23);
  EXPECT_DOUBLE_EQ(f.eval(-1, 0.5, 0), -9.5);
}

// Instructions that do work (not the x, y, z inputs).
std::size_t work(const field::Tape& t) {
  return static_cast<std::size_t>(std::count_if(t.code.begin(), t.code.end(), [](const auto& i) {
    return i.op != field::Op::X && i.op != field::Op::Y && i.op != field::Op::Z;
  }));
}

TEST(Tape, FoldsConstants) {
  using namespace model::vars;
  const auto t = field::compile(x + Expr(2) * Expr(3));
  EXPECT_LE(work(*t), 2u) << t->dump();  // const 6, add
  field::PointEvaluator f(t);
  EXPECT_DOUBLE_EQ(f.eval(1, 0, 0), 7);
  const auto c = field::compile(Expr(2) * Expr(3) + sqrt(Expr(16)));
  EXPECT_EQ(work(*c), 1u) << c->dump();
  EXPECT_EQ(c->code[c->output].op, field::Op::Const) << c->dump();
  EXPECT_DOUBLE_EQ(field::PointEvaluator(c).eval(5, 5, 5), 10);
}

TEST(Tape, MergesRepeatedSubexpressions) {
  const Shape s = rotate(translate(torus(5, 1), 1, 2, 3), Vec3(1, 1, 1), 30);
  const std::size_t one = work(*field::compile(s));
  EXPECT_LE(work(*field::compile(unite(s, s))), one + 1);
  const Shape twin = rotate(translate(torus(5, 1), 1, 2, 3), Vec3(1, 1, 1), 30);
  EXPECT_LE(work(*field::compile(unite(s, twin))), one + 1);
  // Distinct placements are distinct work.
  EXPECT_GT(work(*field::compile(unite(s, translate(s, 1, 0, 0)))), one + 1);
}

TEST(Tape, DumpListsEveryInstruction) {
  const auto t = field::compile(sphere(3));
  const std::string d = t->dump();
  EXPECT_FALSE(d.empty());
  EXPECT_NE(d.find(std::string(field::op_name(field::Op::Sqrt))), std::string::npos) << d;
  EXPECT_GE(static_cast<std::size_t>(std::count(d.begin(), d.end(), '\n')) + 1, t->size()) << d;
  EXPECT_LT(t->output, t->size());
}

TEST(Opcode, OperandCounts) {
  using field::Op;
  EXPECT_EQ(field::operand_count(Op::Const), 0);
  EXPECT_EQ(field::operand_count(Op::X), 0);
  EXPECT_EQ(field::operand_count(Op::Z), 0);
  EXPECT_EQ(field::operand_count(Op::Neg), 1);
  EXPECT_EQ(field::operand_count(Op::Sign), 1);
  EXPECT_EQ(field::operand_count(Op::Add), 2);
  EXPECT_EQ(field::operand_count(Op::Mod), 2);
  EXPECT_EQ(field::operand_count(Op::External), 3);
  EXPECT_EQ(field::op_name(Op::Sqrt), "sqrt");
  EXPECT_EQ(field::op_name(Op::Atan2), "atan2");
}

TEST(Tape, OperandsReferToEarlierRegisters) {
  for (const auto& c : test::full_catalogue()) {
    const auto t = field::compile(c.shape);
    for (std::size_t i = 0; i < t->size(); ++i) {
      const auto& ins = t->code[i];
      const int n = field::operand_count(ins.op);
      if (n >= 1) {
        EXPECT_LT(ins.a, i) << c.name << " instruction " << i;
      }
      if (n >= 2) {
        EXPECT_LT(ins.b, i) << c.name << " instruction " << i;
      }
      if (n >= 3) {
        EXPECT_LT(ins.c, i) << c.name << " instruction " << i;
      }
      if (ins.op == field::Op::External) {
        EXPECT_LT(static_cast<std::size_t>(ins.imm), t->externals.size()) << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace frep
