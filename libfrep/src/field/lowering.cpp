// SPDX-License-Identifier: MIT
// Lowering of a model DAG to a tape: each node kind becomes arithmetic on the registers of the
// point's (possibly transformed) coordinates. Constants are folded and identical instructions
// merged, so shared subshapes and repeated subexpressions cost one evaluation.
// This file holds the emission, the folding and the node kinds; the class is in lowering.hpp,
// and the concerns with reasoning of their own are apart: the exact distances of offset and
// shell (lower_distance.cpp), the arrays folded by proof and the sweep (lower_arrays.cpp), the
// gear formulas (lower_gear.cpp).
#include "lowering.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <tuple>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/parametric_tessellation.hpp"
#include "frep/field/sampled_surface.hpp"
#include "frep/model/parametric.hpp"
#include "frep/model/transforms.hpp"
#include "lower_gear.hpp"
#include "scalar_ops.hpp"

namespace frep::field {
namespace detail {
namespace {

// Of a 3x3 matrix A: the square root of the smallest eigenvalue of AᵀA (closed-form solve).
double smallest_singular_value(const Mat3& a) {
  // The iterative solver: the closed form loses digits on repeated eigenvalues.
  const Eigen::SelfAdjointEigenSolver<Mat3> es(a.transpose() * a, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(es.eigenvalues()(0), 0.0));
}

}  // namespace

Reg Lowering::shape(const Shape& s, const Coords& p) {
  const auto key = std::tuple(s.id(), p.x, p.y, p.z);
  if (auto it = shape_memo_.find(key); it != shape_memo_.end()) return it->second;
  const Reg r = lower(s, p);
  shape_memo_.emplace(key, r);
  return r;
}

// Formula variables: x, y, z (or u, v mapped onto the x and y inputs).
Reg Lowering::formula(const model::Expr& e, const Coords& p, bool uv) {
  const auto key = std::tuple(e.id(), p.x, p.y, p.z);
  if (auto it = expr_memo_.find(key); it != expr_memo_.end()) return it->second;
  Reg r = 0;
  switch (e.op()) {
    case model::ExprOp::Const:
    case model::ExprOp::Param:
      r = c(e.value());
      break;
    case model::ExprOp::Var:
      switch (e.variable()) {
        case model::Var::X:
          r = uv ? c(0) : p.x;
          break;
        case model::Var::Y:
          r = uv ? c(0) : p.y;
          break;
        case model::Var::Z:
          r = uv ? c(0) : p.z;
          break;
        case model::Var::U:
          r = uv ? p.x : c(0);
          break;
        case model::Var::V:
          r = uv ? p.y : c(0);
          break;
      }
      break;
    default: {
      const Op op = expr_op(e.op());
      const Reg a = formula(e.arg(0), p, uv);
      r = e.arity() == 1 ? emit(op, a) : emit(op, a, formula(e.arg(1), p, uv));
    }
  }
  expr_memo_.emplace(key, r);
  return r;
}

// --- emission ------------------------------------------------------------------------------
Reg Lowering::emit(Op op, Reg a, Reg b, Reg cc, double imm) {
  const int n = operand_count(op);
  if (n >= 1 && n <= 2) {
    const bool ca = is_const(a), cb = n < 2 || is_const(b);
    if (ca && cb) return c(detail::apply(op, value(a), n == 2 ? value(b) : 0));
    if (auto s = simplify(op, a, b)) return *s;
  }
  if ((op == Op::Add || op == Op::Mul || op == Op::Min || op == Op::Max) && a > b) std::swap(a, b);
  const auto key = std::tuple(op, a, b, cc, imm);
  if (auto it = cse_.find(key); it != cse_.end()) return it->second;
  const Reg r = Reg(tape_.code.size());
  tape_.code.push_back({op, a, b, cc, imm});
  finite_.push_back(stays_finite(op, a, b, imm));
  cse_.emplace(key, r);
  return r;
}

// Whether register values are finite at every finite point: coordinates, finite constants,
// and ops that keep finite operands finite (overflow past 1e308 aside: model coordinates and
// constants are far below). Division, log, exp, pow, tan and mod can make inf or NaN.
bool Lowering::stays_finite(Op op, Reg a, Reg b, double imm) const {
  switch (op) {
    case Op::Const:
      return std::isfinite(imm);
    case Op::X:
    case Op::Y:
    case Op::Z:
    case Op::Sin:
    case Op::Cos:
    case Op::Atan:
    case Op::Asin:
    case Op::Acos:
    case Op::Sign:
    case Op::Atan2:
      return true;
    case Op::Neg:
    case Op::Abs:
    case Op::Sqrt:
    case Op::Square:
    case Op::Floor:
    case Op::Ceil:
    case Op::Round:
      return finite_[a];
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Min:
    case Op::Max:
      return finite_[a] && finite_[b];
    default:
      return false;
  }
}

// Identities that keep a tape small where builders multiply by 1 or add 0.
std::optional<Reg> Lowering::simplify(Op op, Reg a, Reg b) {
  switch (op) {
    case Op::Add:
      if (is(a, 0)) return b;
      if (is(b, 0)) return a;
      break;
    case Op::Sub:
      if (is(b, 0)) return a;
      if (is(a, 0)) return emit(Op::Neg, b);
      break;
    case Op::Mul:
      if (is(a, 1)) return b;
      if (is(b, 1)) return a;
      // 0 * x = 0 only for an x that is never inf or NaN (0 * inf is NaN).
      if ((is(a, 0) && finite_[b]) || (is(b, 0) && finite_[a])) return c(0);
      if (is(a, -1)) return emit(Op::Neg, b);
      if (is(b, -1)) return emit(Op::Neg, a);
      // The same value twice: a square, whose interval knows it is never negative.
      if (a == b) return emit(Op::Square, a);
      break;
    case Op::Div:
      if (is(b, 1)) return a;
      if (is_const(b) && value(b) != 0) return emit(Op::Mul, a, c(1 / value(b)));
      break;
    case Op::Neg:
      if (tape_.code[a].op == Op::Neg) return tape_.code[a].a;
      break;
    case Op::Min:
    case Op::Max:
      if (a == b) return a;
      break;
    case Op::Pow:
      if (is(b, 1)) return a;
      if (is(b, 2)) return emit(Op::Square, a);
      if (is(b, 0.5)) return emit(Op::Sqrt, a);
      break;
    default:
      break;
  }
  return std::nullopt;
}

Op Lowering::expr_op(model::ExprOp op) {
  using E = model::ExprOp;
  switch (op) {
    case E::Neg:
      return Op::Neg;
    case E::Abs:
      return Op::Abs;
    case E::Sqrt:
      return Op::Sqrt;
    case E::Square:
      return Op::Square;
    case E::Sin:
      return Op::Sin;
    case E::Cos:
      return Op::Cos;
    case E::Tan:
      return Op::Tan;
    case E::Asin:
      return Op::Asin;
    case E::Acos:
      return Op::Acos;
    case E::Atan:
      return Op::Atan;
    case E::Exp:
      return Op::Exp;
    case E::Log:
      return Op::Log;
    case E::Floor:
      return Op::Floor;
    case E::Ceil:
      return Op::Ceil;
    case E::Round:
      return Op::Round;
    case E::Sign:
      return Op::Sign;
    case E::Add:
      return Op::Add;
    case E::Sub:
      return Op::Sub;
    case E::Mul:
      return Op::Mul;
    case E::Div:
      return Op::Div;
    case E::Pow:
      return Op::Pow;
    case E::Min:
      return Op::Min;
    case E::Max:
      return Op::Max;
    case E::Atan2:
      return Op::Atan2;
    case E::Mod:
      return Op::Mod;
    default:
      break;
  }
  throw Error(ErrorCode::Unsupported, "formula", "compile: formula op without a tape op");
}

// Exact distance to a box of half sizes h (also used by cylinders in the (rho, z) plane).
Reg Lowering::box_distance(const std::vector<Reg>& q) {
  Reg outside = c(0), inside = q[0];
  for (Reg qi : q) outside = add(outside, sq(pos(qi)));
  for (std::size_t i = 1; i < q.size(); ++i) inside = max(inside, q[i]);
  return add(sqrt(outside), min(inside, c(0)));
}

Reg Lowering::cone_field(const Coords& p, double r1, double r2, double h) {
  const Reg slab = sub(abs(addc(p.z, -h / 2)), c(h / 2));
  const Reg radius = addc(mulc(p.z, (r2 - r1) / h), r1);
  const double cos_a = h / std::hypot(h, r1 - r2);
  return max(slab, mulc(sub(rho(p), radius), cos_a));
}

Reg Lowering::torus_field(const Coords& p, double R, double r) {
  return addc(len2(addc(rho(p), -R), p.z), -r);
}

Reg Lowering::ellipsoid_field(const Coords& p, double a, double b, double cc) {
  const Reg k = len3(mulc(p.x, 1 / a), mulc(p.y, 1 / b), mulc(p.z, 1 / cc));
  return mulc(addc(k, -1), std::min({a, b, cc}));
}

// Image of the coordinates under the inverse of the affine map m.
Coords Lowering::apply_inverse(const Mat4& m, const Coords& p) {
  const Mat4 inv = m.inverse();
  const Reg in[3] = {p.x, p.y, p.z};
  Reg out[3];
  for (int i = 0; i < 3; ++i) {
    Reg acc = c(inv(i, 3));
    for (int j = 0; j < 3; ++j)
      if (inv(i, j) != 0) acc = add(acc, mulc(in[j], inv(i, j)));
    out[i] = acc;
  }
  return {out[0], out[1], out[2]};
}

// Rotation of the point about z by -angle (a register), i.e. into the frame of a copy.
Coords Lowering::rotate_z_inverse(const Coords& p, Reg angle) {
  const Reg cs = emit(Op::Cos, angle), sn = emit(Op::Sin, angle);
  return {add(mul(cs, p.x), mul(sn, p.y)), sub(mul(cs, p.y), mul(sn, p.x)), p.z};
}

// --- node kinds ----------------------------------------------------------------------------
Reg Lowering::lower(const Shape& s, const Coords& p) {
  const auto P = s.params();
  switch (s.kind()) {
    case NodeKind::Sphere:
      return addc(len3(p.x, p.y, p.z), -P[0]);
    case NodeKind::Ellipsoid:
      return ellipsoid_field(p, P[0], P[1], P[2]);
    case NodeKind::Box:
      return box_distance(
          {addc(abs(p.x), -P[0] / 2), addc(abs(p.y), -P[1] / 2), addc(abs(p.z), -P[2] / 2)});
    case NodeKind::Cylinder:
      return box_distance({addc(rho(p), -P[0]), addc(abs(addc(p.z, -P[1] / 2)), -P[1] / 2)});
    case NodeKind::Cone:
      return cone_field(p, P[0], P[1], P[2]);
    case NodeKind::Torus:
      return torus_field(p, P[0], P[1]);
    case NodeKind::HalfSpace:
      return addc(add(add(mulc(p.x, P[0]), mulc(p.y, P[1])), mulc(p.z, P[2])), -P[3]);
    case NodeKind::Quadric:
      return quadric(p, P);
    case NodeKind::Implicit:
      return formula(s.exprs()[0], p, false);
    case NodeKind::Explicit: {
      Reg f = sub(p.z, formula(s.exprs()[0], p, false));
      f = max(f, sub(c(P[4]), p.z));
      f = max(f, max(sub(c(P[0]), p.x), addc(p.x, -P[1])));
      return max(f, max(sub(c(P[2]), p.y), addc(p.y, -P[3])));
    }
    case NodeKind::Parametric:
    case NodeKind::ParametricEllipsoid:
    case NodeKind::ParametricCylinder:
    case NodeKind::ParametricCone:
    case NodeKind::ParametricTorus:
    case NodeKind::ParametricSeashell:
      return parametric(s, p);
    case NodeKind::Union:
      return fold_children(s, p, Op::Min, false);
    case NodeKind::Intersection:
      return fold_children(s, p, Op::Max, false);
    case NodeKind::Difference:
      return fold_children(s, p, Op::Max, true);
    case NodeKind::RUnion:
      return r_fold(s, p, -1.0, false);
    case NodeKind::RIntersection:
      return r_fold(s, p, +1.0, false);
    case NodeKind::RDifference:
      return r_fold(s, p, +1.0, true);
    case NodeKind::SuperEllipticUnion: {
      const Reg a = shape(s.child(0), p), b = shape(s.child(1), p);
      const Reg ta = pow_c(pos(sub(c(1), mulc(a, 1 / P[0]))), P[2]);
      const Reg tb = pow_c(pos(sub(c(1), mulc(b, 1 / P[1]))), P[2]);
      return sub(sub(c(1), ta), tb);
    }
    case NodeKind::SuperEllipticIntersection: {
      const Reg a = shape(s.child(0), p), b = shape(s.child(1), p);
      const Reg ta = pow_c(pos(addc(mulc(a, 1 / P[0]), 1)), P[2]);
      const Reg tb = pow_c(pos(addc(mulc(b, 1 / P[1]), 1)), P[2]);
      return addc(add(ta, tb), -1);
    }
    case NodeKind::DisplacementUnion:
    case NodeKind::DisplacementIntersection: {
      const Reg a = shape(s.child(0), p), b = shape(s.child(1), p);
      const double sign = s.kind() == NodeKind::DisplacementUnion ? -1.0 : 1.0;
      const Reg r = add(add(a, b), mulc(len2(a, b), sign));
      const Reg den = addc(add(sq(mulc(a, 1 / P[1])), sq(mulc(b, 1 / P[2]))), 1);
      return sub(r, div(c(P[0]), den));
    }
    case NodeKind::RoundUnion: {
      const Reg a = shape(s.child(0), p), b = shape(s.child(1), p);
      const double r = P[0];
      return sub(max(c(r), min(a, b)), len2(pos(sub(c(r), a)), pos(sub(c(r), b))));
    }
    case NodeKind::RoundIntersection:
    case NodeKind::RoundDifference: {
      const Reg a = shape(s.child(0), p);
      Reg b = shape(s.child(1), p);
      if (s.kind() == NodeKind::RoundDifference) b = neg(b);
      const double r = P[0];
      return add(min(c(-r), max(a, b)), len2(pos(addc(a, r)), pos(addc(b, r))));
    }
    case NodeKind::Translate:
    case NodeKind::Rotate:
    case NodeKind::Scale:
    case NodeKind::Shear:
    case NodeKind::Affine: {
      const Mat4 m = model::transform_matrix(s);
      // The smallest singular value keeps the transformed field's Lipschitz bound.
      const double smin = smallest_singular_value(m.topLeftCorner<3, 3>());
      const Reg f = shape(s.child(0), apply_inverse(m, p));
      return std::abs(smin - 1) < 1e-12 ? f : mulc(f, smin);
    }
    case NodeKind::PolarArray:
      return polar_array(s, p);
    case NodeKind::LinearArray:
      return linear_array(s, p);
    case NodeKind::Offset: {
      // Outward, the distance must be exact outside the operand; inward, inside it.
      const Distance d = distance(s.child(0), p);
      const bool exact = P[0] >= 0 ? d.outside : d.inside;
      if (!exact) warn_if_not_distance(s.child(0), "offset", P[0]);
      return addc(d.r, -P[0]);
    }
    case NodeKind::Shell: {  // the wall lies inside the operand
      const Distance d = distance(s.child(0), p);
      if (!d.inside) warn_if_not_distance(s.child(0), "shell", P[0]);
      return max(d.r, neg(addc(d.r, P[0])));
    }
    case NodeKind::HelicalSweep:
      return helical_sweep(s, p);
    case NodeKind::Capsule: {  // exact distance: to the segment 0 <= z <= h, minus r
      const Reg beyond = pos(addc(abs(addc(p.z, -P[1] / 2)), -P[1] / 2));  // past an end
      return addc(len3(p.x, p.y, beyond), -P[0]);
    }
    case NodeKind::InvoluteGear:
    case NodeKind::Rack:
    case NodeKind::BevelGear:
      // The memo is keyed by formula node addresses: the formula must outlive the lowering.
      return formula(kept_.emplace_back(detail::gear_field(s)), p, false);
  }
  throw Error(ErrorCode::Unsupported, "shape",
              "compile: no lowering for node kind " + std::string(s.kind_name()));
}

Reg Lowering::pow_c(Reg a, double t) {
  if (t == std::floor(t) && t <= 8) {  // small integer powers as products: exact and cheap
    Reg r = a;
    for (int i = 1; i < int(t); ++i) r = mul(r, a);
    return r;
  }
  return emit(Op::Pow, a, c(t));
}

Reg Lowering::quadric(const Coords& p, std::span<const double> q) {
  // A x² + B y² + C z² + 2D xy + 2E xz + 2F yz + 2G x + 2H y + 2J z + K
  const Reg x = p.x, y = p.y, z = p.z;
  Reg f = c(q[9]);
  f = add(f, mulc(sq(x), q[0]));
  f = add(f, mulc(sq(y), q[1]));
  f = add(f, mulc(sq(z), q[2]));
  if (q[3] != 0) f = add(f, mulc(mul(x, y), 2 * q[3]));
  if (q[4] != 0) f = add(f, mulc(mul(x, z), 2 * q[4]));
  if (q[5] != 0) f = add(f, mulc(mul(y, z), 2 * q[5]));
  f = add(f, mulc(x, 2 * q[6]));
  f = add(f, mulc(y, 2 * q[7]));
  return add(f, mulc(z, 2 * q[8]));
}

Reg Lowering::fold_children(const Shape& s, const Coords& p, Op op, bool negate_rest) {
  Reg r = shape(s.child(0), p);
  for (std::size_t i = 1; i < s.children().size(); ++i) {
    Reg k = shape(s.child(i), p);
    r = emit(op, r, negate_rest ? neg(k) : k);
  }
  return r;
}

// R-functions: F1 + F2 + sign * sqrt(F1² + F2²), left to right.
Reg Lowering::r_fold(const Shape& s, const Coords& p, double sign, bool negate_rest) {
  Reg r = shape(s.child(0), p);
  for (std::size_t i = 1; i < s.children().size(); ++i) {
    Reg k = shape(s.child(i), p);
    if (negate_rest) k = neg(k);
    r = add(add(r, k), mulc(len2(r, k), sign));
  }
  return r;
}

Reg Lowering::parametric(const Shape& s, const Coords& p) {
  const auto P = s.params();
  const model::ParametricSurface surf = model::parametric_surface(s);
  const double t = surf.domain.thickness;
  const auto own = P.subspan(model::kParametricDomainParams.size());
  Reg f = 0;
  switch (s.kind()) {
    case NodeKind::ParametricEllipsoid:
      f = ellipsoid_field(p, own[0], own[1], own[2]);
      break;
    case NodeKind::ParametricTorus:
      f = torus_field(p, own[0], own[1]);
      break;
    case NodeKind::ParametricCylinder: {
      const double z0 = own[2] * surf.domain.v0, z1 = own[2] * surf.domain.v1;
      const Reg side = mulc(addc(len2(mulc(p.x, 1 / own[0]), mulc(p.y, 1 / own[1])), -1),
                            std::min(own[0], own[1]));
      const Reg slab = addc(abs(addc(p.z, -(z0 + z1) / 2)), -(z1 - z0) / 2);
      f = t > 0 ? max(addc(abs(side), -t / 2), slab) : max(side, slab);
      return f;
    }
    case NodeKind::ParametricCone: {
      const double r1 = own[0], r2 = own[1], r3 = own[2], k = own[3];
      const double u0 = surf.domain.u0, u1 = surf.domain.u1;
      const Coords q{p.x, p.y, addc(p.z, -r3 * u0)};
      const double h = r3 * (u1 - u0);
      f = cone_field(q, r1 - r2 * u0 / k, std::max(0.0, r1 - r2 * u1 / k), h);
      if (t > 0) {
        const Reg slab = addc(abs(addc(q.z, -h / 2)), -h / 2);
        return max(addc(abs(f), -t / 2), slab);
      }
      return f;
    }
    default: {
      const bool closed = surf.domain.closed();
      if (!closed && t <= 0)
        throw Error(ErrorCode::Unsupported, "thickness",
                    std::string(s.kind_name()) +
                        ": an open surface is not a solid; valid: thickness > 0 to thicken it");
      std::vector<Vec3> vertices;
      std::vector<std::array<std::uint32_t, 3>> triangles;
      tessellate_uniform(surf, options_.parametric_samples, vertices, triangles);
      if (closed) orient_outward(vertices, triangles);
      auto field =
          std::make_shared<SampledSurface>(std::move(vertices), std::move(triangles), closed);
      tape_.externals.push_back(field);
      f = emit(Op::External, p.x, p.y, p.z, double(tape_.externals.size() - 1));
      if (!closed) return addc(f, -t / 2);
      break;
    }
  }
  return t > 0 ? addc(abs(f), -t / 2) : f;
}

}  // namespace detail

using detail::Coords;
using detail::Lowering;
using detail::Reg;

std::shared_ptr<const Tape> compile(const model::Shape& shape, const CompileOptions& options) {
  Lowering l(options);
  const Coords p = l.inputs();
  const Reg out = l.shape(shape, p);
  auto tape = std::make_shared<Tape>(l.finish(out));
  tape->bounds = bounds(shape);
  return tape;
}

std::shared_ptr<const Tape> compile(const model::Expr& formula, bool uv) {
  const CompileOptions options;
  Lowering l(options);
  const Coords p = l.inputs();
  const Reg out = l.formula(formula, p, uv);
  return std::make_shared<Tape>(l.finish(out));
}

}  // namespace frep::field
