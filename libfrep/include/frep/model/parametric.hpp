// SPDX-License-Identifier: MIT
// Parametric surfaces r(u, v) over a (u, v) box (paper eq. 3-6, 9, 10). The paper's shapes keep
// their own node kinds, so the field layer can use their exact implicit form; a general surface
// reaches the field world through a distance to its tessellation (see field/sampled_surface.hpp).
#pragma once

#include <array>

#include "frep/model/expr.hpp"
#include "frep/model/shape.hpp"

namespace frep::model {

/// The (u, v) box and how its sides are joined. A periodic direction is welded at its seam; a
/// pole side collapses to one point. A surface is closed when every side is welded or a pole.
struct ParametricDomain {
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  bool periodic_u = false, periodic_v = false;
  bool pole_u0 = false, pole_u1 = false, pole_v0 = false, pole_v1 = false;
  /// > 0 turns an open surface into a solid shell of this thickness (mm), centred on it.
  double thickness = 0;

  bool closed() const {
    return (periodic_u || (pole_u0 && pole_u1)) && (periodic_v || (pole_v0 && pole_v1));
  }
};

/// The three coordinate formulas in u, v and the domain of a parametric shape.
struct ParametricSurface {
  std::array<Expr, 3> r;  ///< x(u, v), y(u, v), z(u, v)
  ParametricDomain domain;
};

/// The surface of any parametric kind (general or one of the paper's).
/// Precondition: is_parametric(s.kind()).
ParametricSurface parametric_surface(const Shape& s);

/// A general surface r(u, v) = (x, y, z) in the variables u, v (vars::u, vars::v). A closed
/// surface bounds a solid; an open one is a solid only with domain.thickness > 0. Rejects an
/// empty domain, formulas in x, y or z, and a negative thickness.
Shape parametric(const Expr& x, const Expr& y, const Expr& z, const ParametricDomain& domain);

/// Paper eq. 4: (r1 cos u sin v, r2 sin u sin v, r3 cos v), u in [0, 2π] (periodic), v in [0, π]
/// with poles (the paper's v in [0, 2π] covers the surface twice). r1, r2, r3 > 0.
Shape parametric_ellipsoid(double r1, double r2, double r3);
/// Eq. 4 with r1 = r2 = r3 = r.
Shape parametric_sphere(double r);
/// Paper eq. 5: (r1 cos u, r2 sin u, r3 v), u in [0, 2π] periodic, v in [0, 2π]: an open tube
/// of height 2π r3, whose solid is the capped (elliptic) cylinder. r1, r2, r3 > 0.
Shape parametric_cylinder(double r1, double r2, double r3);
/// Paper eq. 6: ((r1 - r2 u / k) cos v, (r1 - r2 u / k) sin v, r3 u), v in [0, 2π] periodic,
/// u in [0, u_max]; u_max = k r1 / r2 reaches the apex (a cone, pole at u_max), a smaller u_max
/// gives a truncated cone. Its solid is the capped cone. r1, r2, r3, k > 0, 0 < u_max <= k r1/r2.
Shape parametric_cone(double r1, double r2, double r3, double k, double u_max);
/// Paper eq. 9: ((R + r cos v) cos u, (R + r cos v) sin u, r sin v), u, v in [0, 2π], both
/// periodic: a closed ring torus, 0 < r < R.
Shape parametric_torus(double R, double r);
/// Paper eq. 10 (a seashell), u in [0, 2kπ] (pole at u = 0), v in [0, 2π] periodic:
///   x = 2 (1 - e^(u / 2kπ)) cos u cos²(v/2), y = 2 (-1 + e^(u / 2kπ)) sin u cos²(v/2),
///   z = 1 - e^(u / kπ) - sin v + e^(u / 2kπ) sin v.
/// Open at u = 2kπ: a solid only with thickness > 0. k > 0 (the paper draws k = 3).
Shape parametric_seashell(double k, double thickness = 0);

}  // namespace frep::model
