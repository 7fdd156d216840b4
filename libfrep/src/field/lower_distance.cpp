// SPDX-License-Identifier: MIT
// The lowering's exact signed Euclidean distances, which offset and shell need for a wall of
// the asked thickness: per node kind, where the distance is exact (outside, inside or both), and
// the warning where it is not. Apart from lowering.cpp: only offset and shell use it, and its
// rules (which kinds and maps keep a distance exact) are a reasoning of their own.
#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>
#include <string>

#include "ellipsoid_distance.hpp"
#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/model/patterns.hpp"
#include "frep/model/transforms.hpp"
#include "lowering.hpp"

namespace frep::field::detail {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

// An offset or shell whose operand has no known Euclidean distance offsets its field instead:
// says so on stderr, once per operand, when |∇F| near the surface is not within 10% of 1 (the
// wall is then not `amount` thick everywhere). Samples a 16³ grid of the operand's bounds.
void warn_if_not_distance(const Shape& operand, std::string_view what, double amount) {
  static std::mutex mutex;
  static std::set<const model::Node*> warned;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (warned.count(operand.id())) return;
  }
  const Box3 b = bounds(operand);
  std::string why;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  if (!b.is_bounded()) {
    why = "its bounds are unknown, so its gradient was not checked";
  } else {
    const Box3 region = b.expanded(std::abs(amount));
    GradientEvaluator ge(compile(operand));
    constexpr int n = 16;
    const Vec3 step = region.size() / n;
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const Vec3 q = region.lo + step.cwiseProduct(Vec3(i, j, k));
          const ValueGradient vg = ge.eval(q);
          // Near the band between the surface and the offset surface.
          if (!(std::abs(vg.value) <= std::abs(amount) + step.norm())) continue;
          const double g = vg.gradient.norm();
          if (!std::isfinite(g)) continue;
          lo = std::min(lo, g);
          hi = std::max(hi, g);
        }
    if (hi > 0 && (lo < 0.9 || hi > 1.1))
      why = "|grad F| ranges from " + format_number(lo) + " to " + format_number(hi) +
            " near its surface";
  }
  const std::lock_guard<std::mutex> lock(mutex);
  if (!warned.insert(operand.id()).second || why.empty()) return;
  std::cerr << "frep: warning: " << what << " " << format_number(amount) << " of "
            << operand.kind_name() << ": its field is not a Euclidean distance (" << why
            << "), so the " << what << " is of the field and its thickness varies\n";
}

Lowering::Distance Lowering::distance(const Shape& s, const Coords& p) {
  const auto P = s.params();
  switch (s.kind()) {
    case NodeKind::Sphere:
    case NodeKind::Box:
    case NodeKind::Cylinder:
    case NodeKind::Torus:
    case NodeKind::Capsule:
      return {shape(s, p), true, true};
    case NodeKind::Ellipsoid:
      return {ellipsoid_distance(Vec3(P[0], P[1], P[2]), p), true, true};
    case NodeKind::Cone:
      return {cone_distance(p, P[0], P[1], P[2]), true, true};
    case NodeKind::HalfSpace:
      return {mulc(shape(s, p), 1 / Vec3(P[0], P[1], P[2]).norm()), true, true};
    case NodeKind::Union: {
      Distance d = distance(s.child(0), p);
      for (std::size_t i = 1; i < s.children().size(); ++i) {
        const Distance k = distance(s.child(i), p);
        d = {min(d.r, k.r), d.outside && k.outside, false};
      }
      return d;
    }
    case NodeKind::Intersection:
    case NodeKind::Difference: {
      const bool diff = s.kind() == NodeKind::Difference;
      Distance d = distance(s.child(0), p);
      for (std::size_t i = 1; i < s.children().size(); ++i) {
        const Distance k = distance(s.child(i), p);
        // Inside A - B is inside A and outside B.
        d = {max(d.r, diff ? neg(k.r) : k.r), false, d.inside && (diff ? k.outside : k.inside)};
      }
      return d;
    }
    case NodeKind::Translate:
    case NodeKind::Rotate:
    case NodeKind::Scale:
    case NodeKind::Shear:
    case NodeKind::Affine:
      return affine_distance(model::transform_matrix(s), s.child(0), s, p);
    case NodeKind::Offset: {
      const Distance d = distance(s.child(0), p);
      return {addc(d.r, -P[0]), d.outside && P[0] >= 0, d.inside && P[0] <= 0};
    }
    case NodeKind::PolarArray:
    case NodeKind::LinearArray: {
      // The union of the copies, unfolded: the nearest copy need not be the sector's own.
      const int n = int(s.param("n"));
      if (n > 64) break;
      const Shape& child = s.child(0);
      Distance d = distance(child, p);
      for (int i = 1; i < n; ++i) {
        Coords q;
        if (s.kind() == NodeKind::PolarArray) {
          q = rotate_z_inverse(p, c(i * model::polar_step_deg(s) * kPi / 180));
        } else {
          q = {addc(p.x, -i * s.param("dx")), addc(p.y, -i * s.param("dy")),
               addc(p.z, -i * s.param("dz"))};
        }
        const Distance k = distance(child, q);
        d = {min(d.r, k.r), d.outside && k.outside, false};
      }
      return d;
    }
    default:
      break;
  }
  return {shape(s, p), false, false};
}

// Distance to the image of `child` under the affine map m (`node` is the outermost transform
// node, whose field is the fallback). Similarities scale the child's distance; other maps are
// exact for an ellipsoid (the image is an ellipsoid: the map's singular values times its axes)
// and for a box or a circular cylinder whose axes the map keeps orthogonal.
Lowering::Distance Lowering::affine_distance(const Mat4& m, const Shape& child, const Shape& node,
                                             const Coords& p) {
  if (model::is_transform(child.kind()))
    return affine_distance(m * model::transform_matrix(child), child.child(0), node, p);
  const Mat3 L = m.topLeftCorner<3, 3>();
  const Vec3 t = m.topRightCorner<3, 1>();
  const Mat3 g = L.transpose() * L;
  const double s2 = g.trace() / 3;
  if ((g - s2 * Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-12 * s2) {
    Distance d = distance(child, apply_inverse(m, p));
    const double scale = std::sqrt(s2);
    if (std::abs(scale - 1) > 1e-15) d.r = mulc(d.r, scale);
    return d;
  }
  const auto P = child.params();
  if (child.kind() == NodeKind::Sphere || child.kind() == NodeKind::Ellipsoid) {
    const Vec3 axes =
        child.kind() == NodeKind::Sphere ? Vec3::Constant(P[0]) : Vec3(P[0], P[1], P[2]);
    const Eigen::JacobiSVD<Mat3> svd(L * axes.asDiagonal(), Eigen::ComputeFullU);
    const Mat3 ut = svd.matrixU().transpose();
    return {ellipsoid_distance(svd.singularValues(), apply(ut, -ut * t, p)), true, true};
  }
  const Vec3 d2 = g.diagonal();
  const bool orthogonal = std::abs(g(0, 1)) <= 1e-12 * s2 && std::abs(g(0, 2)) <= 1e-12 * s2 &&
                          std::abs(g(1, 2)) <= 1e-12 * s2;
  if (orthogonal) {
    const Vec3 D = d2.cwiseSqrt();
    const Mat3 rt = (L * D.cwiseInverse().asDiagonal()).transpose();  // the rotation's inverse
    const Coords q = apply(rt, -rt * t, p);
    if (child.kind() == NodeKind::Box) {
      const Vec3 h = D.cwiseProduct(Vec3(P[0], P[1], P[2])) / 2;
      return {
          box_distance({addc(abs(q.x), -h.x()), addc(abs(q.y), -h.y()), addc(abs(q.z), -h.z())}),
          true, true};
    }
    if (child.kind() == NodeKind::Cylinder && std::abs(D.x() - D.y()) <= 1e-12 * D.x()) {
      const double r = P[0] * D.x(), h = P[1] * D.z();
      return {box_distance({addc(rho(q), -r), addc(abs(addc(q.z, -h / 2)), -h / 2)}), true, true};
    }
  }
  return {shape(node, p), false, false};
}

// a p + b.
Coords Lowering::apply(const Mat3& a, const Vec3& b, const Coords& p) {
  const Reg in[3] = {p.x, p.y, p.z};
  Reg out[3];
  for (int i = 0; i < 3; ++i) {
    Reg acc = c(b[i]);
    for (int j = 0; j < 3; ++j)
      if (a(i, j) != 0) acc = add(acc, mulc(in[j], a(i, j)));
    out[i] = acc;
  }
  return {out[0], out[1], out[2]};
}

Reg Lowering::ellipsoid_distance(const Vec3& axes, const Coords& q) {
  if (axes.maxCoeff() - axes.minCoeff() <= 1e-15 * axes.maxCoeff())
    return addc(len3(q.x, q.y, q.z), -axes.x());
  tape_.externals.push_back(
      std::make_shared<detail::EllipsoidDistance>(axes.x(), axes.y(), axes.z()));
  return emit(Op::External, q.x, q.y, q.z, double(tape_.externals.size() - 1));
}

// Exact distance to the truncated cone (r1 at z = 0, r2 at z = h): in the half-plane (rho, z)
// the distance to its bottom, side and top segments, signed by the cone's own field.
Reg Lowering::cone_distance(const Coords& p, double r1, double r2, double h) {
  const Reg r = rho(p);
  const auto segment = [&](double a0, double a1, double b0, double b1) {
    const double e0 = b0 - a0, e1 = b1 - a1, squared = e0 * e0 + e1 * e1;
    const Reg u = addc(r, -a0), v = addc(p.z, -a1);
    if (squared == 0) return len2(u, v);
    const Reg t = clamp(add(mulc(u, e0 / squared), mulc(v, e1 / squared)), 0, 1);
    return len2(sub(u, mulc(t, e0)), sub(v, mulc(t, e1)));
  };
  const Reg d = min(min(segment(0, 0, r1, 0), segment(r1, 0, r2, h)), segment(r2, h, 0, h));
  return mul(emit(Op::Sign, cone_field(p, r1, r2, h)), d);
}

}  // namespace frep::field::detail
