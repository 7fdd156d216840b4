// SPDX-License-Identifier: MIT
// Builders of the blend nodes.
#include "frep/model/blends.hpp"

#include <cmath>

#include "frep/error.hpp"

namespace frep::model {
namespace {

void require_positive(const char* owner, const char* param, double v) {
  require(std::isfinite(v) && v > 0, owner, param, v, std::string(param) + " > 0");
}

Shape super_elliptic(NodeKind kind, const char* owner, const Shape& a, const Shape& b, double d1,
                     double d2, double t) {
  require_positive(owner, "d1", d1);
  require_positive(owner, "d2", d2);
  require(std::isfinite(t) && t >= 1, owner, "t", t, "t >= 1");
  return make_shape(kind, {d1, d2, t}, {a, b});
}

Shape displacement(NodeKind kind, const char* owner, const Shape& a, const Shape& b, double a0,
                   double a1, double a2) {
  require(std::isfinite(a0), owner, "a0", a0, "finite");
  require_positive(owner, "a1", a1);
  require_positive(owner, "a2", a2);
  return make_shape(kind, {a0, a1, a2}, {a, b});
}

Shape round(NodeKind kind, const char* owner, const Shape& a, const Shape& b, double r) {
  require_positive(owner, "r", r);
  return make_shape(kind, {r}, {a, b});
}

}  // namespace

Shape super_elliptic_union(const Shape& a, const Shape& b, double d1, double d2, double t) {
  return super_elliptic(NodeKind::SuperEllipticUnion, "super_elliptic_union", a, b, d1, d2, t);
}
Shape super_elliptic_intersection(const Shape& a, const Shape& b, double d1, double d2, double t) {
  return super_elliptic(NodeKind::SuperEllipticIntersection, "super_elliptic_intersection", a, b,
                        d1, d2, t);
}
Shape displacement_union(const Shape& a, const Shape& b, double a0, double a1, double a2) {
  return displacement(NodeKind::DisplacementUnion, "displacement_union", a, b, a0, a1, a2);
}
Shape displacement_intersection(const Shape& a, const Shape& b, double a0, double a1, double a2) {
  return displacement(NodeKind::DisplacementIntersection, "displacement_intersection", a, b, a0, a1,
                      a2);
}
Shape round_union(const Shape& a, const Shape& b, double r) {
  return round(NodeKind::RoundUnion, "round_union", a, b, r);
}
Shape round_intersection(const Shape& a, const Shape& b, double r) {
  return round(NodeKind::RoundIntersection, "round_intersection", a, b, r);
}
Shape round_difference(const Shape& a, const Shape& b, double r) {
  return round(NodeKind::RoundDifference, "round_difference", a, b, r);
}

}  // namespace frep::model
