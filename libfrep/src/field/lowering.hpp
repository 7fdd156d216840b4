// SPDX-License-Identifier: MIT
// The lowering of a model DAG to a tape (internal to frep_field): one class whose members are
// defined by concern in lowering.cpp (emission, folding, the node kinds), lower_distance.cpp
// (exact Euclidean distances for offset and shell) and lower_arrays.cpp (arrays folded by
// symmetry where their region is proven, and the helical sweep).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "frep/field/tape.hpp"
#include "frep/geometry.hpp"
#include "frep/model/expr.hpp"
#include "frep/model/shape.hpp"

namespace frep::field::detail {

using model::NodeKind;
using model::Shape;
using Reg = std::uint32_t;

/// The registers of a point's (possibly transformed) coordinates.
struct Coords {
  Reg x, y, z;
  auto key() const { return std::tuple(x, y, z); }
};

// What a lowering shares with the lowerings it starts to check whether an array's child fits
// its sector or slab: each (child, region) answer, so a child nested in n folded arrays is
// compiled and checked once, not 2^n times.
using FitKey = std::tuple<const model::Node*, int, double, double, double, double>;
using FitCache = std::map<FitKey, bool>;

/// Warns on stderr when an offset or shell falls back to its operand's field (lower_distance.cpp).
void warn_if_not_distance(const Shape& operand, std::string_view what, double amount);

/// Builds one tape: inputs(), then shape() or formula() for the output register, then finish().
class Lowering {
 public:
  explicit Lowering(const CompileOptions& options, FitCache* shared = nullptr)
      : options_(options), fits_(shared ? *shared : own_fits_) {}

  Tape finish(Reg out) {
    tape_.output = out;
    return std::move(tape_);
  }

  Coords inputs() { return {emit(Op::X), emit(Op::Y), emit(Op::Z)}; }

  Reg shape(const Shape& s, const Coords& p);
  Reg formula(const model::Expr& e, const Coords& p, bool uv);

 private:
  // --- emission (lowering.cpp) -------------------------------------------------------------
  Reg emit(Op op, Reg a = 0, Reg b = 0, Reg cc = 0, double imm = 0);
  bool stays_finite(Op op, Reg a, Reg b, double imm) const;

  Reg c(double v) {
    if (v == 0) v = 0;  // one register for +0 and -0
    return emit(Op::Const, 0, 0, 0, v);
  }
  bool is_const(Reg r) const { return tape_.code[r].op == Op::Const; }
  double value(Reg r) const { return tape_.code[r].imm; }
  bool is(Reg r, double v) const { return is_const(r) && value(r) == v; }

  std::optional<Reg> simplify(Op op, Reg a, Reg b);
  static Op expr_op(model::ExprOp op);

  // --- arithmetic helpers ------------------------------------------------------------------
  Reg add(Reg a, Reg b) { return emit(Op::Add, a, b); }
  Reg sub(Reg a, Reg b) { return emit(Op::Sub, a, b); }
  Reg mul(Reg a, Reg b) { return emit(Op::Mul, a, b); }
  Reg div(Reg a, Reg b) { return emit(Op::Div, a, b); }
  Reg neg(Reg a) { return emit(Op::Neg, a); }
  Reg min(Reg a, Reg b) { return emit(Op::Min, a, b); }
  Reg max(Reg a, Reg b) { return emit(Op::Max, a, b); }
  Reg sq(Reg a) { return emit(Op::Square, a); }
  Reg sqrt(Reg a) { return emit(Op::Sqrt, a); }
  Reg abs(Reg a) { return emit(Op::Abs, a); }
  Reg addc(Reg a, double v) { return add(a, c(v)); }
  Reg mulc(Reg a, double v) { return mul(a, c(v)); }
  Reg pos(Reg a) { return max(a, c(0)); }  // [a]+
  Reg len2(Reg a, Reg b) { return sqrt(add(sq(a), sq(b))); }
  Reg len3(Reg a, Reg b, Reg d) { return sqrt(add(add(sq(a), sq(b)), sq(d))); }
  Reg clamp(Reg a, double lo, double hi) { return min(max(a, c(lo)), c(hi)); }

  // --- fields shared by the node kinds and the distances (lowering.cpp) ---------------------
  Reg box_distance(const std::vector<Reg>& q);
  Reg rho(const Coords& p) { return len2(p.x, p.y); }
  Reg cone_field(const Coords& p, double r1, double r2, double h);
  Reg torus_field(const Coords& p, double R, double r);
  Reg ellipsoid_field(const Coords& p, double a, double b, double cc);
  Coords apply_inverse(const Mat4& m, const Coords& p);
  Coords rotate_z_inverse(const Coords& p, Reg angle);

  // --- node kinds (lowering.cpp) -------------------------------------------------------------
  Reg lower(const Shape& s, const Coords& p);
  Reg pow_c(Reg a, double t);
  Reg quadric(const Coords& p, std::span<const double> q);
  Reg fold_children(const Shape& s, const Coords& p, Op op, bool negate_rest);
  Reg r_fold(const Shape& s, const Coords& p, double sign, bool negate_rest);
  Reg parametric(const Shape& s, const Coords& p);

  // --- Euclidean distances (offset, shell; lower_distance.cpp) -------------------------------
  // A field of the same solid that is its exact signed Euclidean distance outside it, inside
  // it, or both: a union's min is exact only outside, an intersection's max only inside.
  // Where neither is known, the shape's own field, marked inexact.
  struct Distance {
    Reg r;
    bool outside = false, inside = false;
  };

  Distance distance(const Shape& s, const Coords& p);
  Distance affine_distance(const Mat4& m, const Shape& child, const Shape& node, const Coords& p);
  Coords apply(const Mat3& a, const Vec3& b, const Coords& p);
  Reg ellipsoid_distance(const Vec3& axes, const Coords& q);
  Reg cone_distance(const Coords& p, double r1, double r2, double h);

  // --- arrays and sweeps (lower_arrays.cpp) --------------------------------------------------
  bool solid_within(const Shape& child, const std::function<bool(const Box3&)>& inside_region,
                    const FitKey& region);
  bool check_within(const Shape& child, const std::function<bool(const Box3&)>& inside_region);
  bool fits_sector(const Shape& child, double half_step);
  Reg polar_array(const Shape& s, const Coords& p);
  Reg linear_array(const Shape& s, const Coords& p);
  Reg helical_sweep(const Shape& s, const Coords& p);

  const CompileOptions& options_;
  Tape tape_;
  std::map<std::tuple<Op, Reg, Reg, Reg, double>, Reg> cse_;
  std::map<std::tuple<const model::Node*, Reg, Reg, Reg>, Reg> shape_memo_;
  std::map<std::tuple<const void*, Reg, Reg, Reg>, Reg> expr_memo_;
  std::vector<model::Expr> kept_;  // formulas made during the lowering (gear kinds)
  std::vector<bool> finite_;       // per register: stays_finite()
  FitCache own_fits_;
  FitCache& fits_;  // own_fits_, or the lowering's that started this one
};

}  // namespace frep::field::detail
