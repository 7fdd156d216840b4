// SPDX-License-Identifier: MIT
// Builders of parametric surfaces: the general r(u, v) and the paper's eq. 4-6, 9, 10.
#include "frep/model/parametric.hpp"

#include <cmath>
#include <numbers>

#include "frep/error.hpp"

namespace frep::model {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

std::vector<double> domain_params(const ParametricDomain& d) {
  return {d.u0,
          d.u1,
          d.v0,
          d.v1,
          double(d.periodic_u),
          double(d.periodic_v),
          double(d.pole_u0),
          double(d.pole_u1),
          double(d.pole_v0),
          double(d.pole_v1),
          d.thickness};
}

void validate_domain(const ParametricDomain& d, const char* owner) {
  require(std::isfinite(d.u0), owner, "u0", d.u0, "finite");
  require(std::isfinite(d.v0), owner, "v0", d.v0, "finite");
  require(std::isfinite(d.u1) && d.u1 > d.u0, owner, "u1", d.u1,
          "u1 > u0 = " + format_number(d.u0));
  require(std::isfinite(d.v1) && d.v1 > d.v0, owner, "v1", d.v1,
          "v1 > v0 = " + format_number(d.v0));
  require(std::isfinite(d.thickness) && d.thickness >= 0, owner, "thickness", d.thickness,
          "thickness >= 0");
}

void require_positive(const char* owner, const char* param, double v) {
  require(std::isfinite(v) && v > 0, owner, param, v, std::string(param) + " > 0");
}

Shape make_parametric(NodeKind kind, const ParametricDomain& d, std::vector<double> own,
                      const Expr& x, const Expr& y, const Expr& z) {
  std::vector<double> params = domain_params(d);
  params.insert(params.end(), own.begin(), own.end());
  return make_shape(kind, std::move(params), {}, {x, y, z});
}

}  // namespace

ParametricSurface parametric_surface(const Shape& s) {
  if (!is_parametric(s.kind()))
    throw Error(ErrorCode::InvalidParameter, "shape",
                std::string("parametric_surface: ") + std::string(s.kind_name()) +
                    " is not a parametric surface");
  const auto p = s.params();
  ParametricSurface out{{s.exprs()[0], s.exprs()[1], s.exprs()[2]}, {}};
  ParametricDomain& d = out.domain;
  d.u0 = p[0], d.u1 = p[1], d.v0 = p[2], d.v1 = p[3];
  d.periodic_u = p[4] != 0, d.periodic_v = p[5] != 0;
  d.pole_u0 = p[6] != 0, d.pole_u1 = p[7] != 0, d.pole_v0 = p[8] != 0, d.pole_v1 = p[9] != 0;
  d.thickness = p[10];
  return out;
}

Shape parametric(const Expr& x, const Expr& y, const Expr& z, const ParametricDomain& domain) {
  validate_domain(domain, "parametric");
  for (const Expr* e : {&x, &y, &z})
    if (uses_variable(*e, Var::X) || uses_variable(*e, Var::Y) || uses_variable(*e, Var::Z))
      throw Error(ErrorCode::InvalidParameter, "r",
                  "parametric: r(u, v) uses x, y or z; valid: u, v and parameters");
  return make_parametric(NodeKind::Parametric, domain, {}, x, y, z);
}

Shape parametric_ellipsoid(double r1, double r2, double r3) {
  require_positive("parametric_ellipsoid", "r1", r1);
  require_positive("parametric_ellipsoid", "r2", r2);
  require_positive("parametric_ellipsoid", "r3", r3);
  using namespace vars;
  ParametricDomain d{.u0 = 0,
                     .u1 = kTwoPi,
                     .v0 = 0,
                     .v1 = std::numbers::pi,
                     .periodic_u = true,
                     .pole_v0 = true,
                     .pole_v1 = true};
  return make_parametric(NodeKind::ParametricEllipsoid, d, {r1, r2, r3}, r1 * cos(u) * sin(v),
                         r2 * sin(u) * sin(v), r3 * cos(v));
}

Shape parametric_sphere(double r) {
  require_positive("parametric_sphere", "r", r);
  return parametric_ellipsoid(r, r, r);
}

Shape parametric_cylinder(double r1, double r2, double r3) {
  require_positive("parametric_cylinder", "r1", r1);
  require_positive("parametric_cylinder", "r2", r2);
  require_positive("parametric_cylinder", "r3", r3);
  using namespace vars;
  ParametricDomain d{.u0 = 0, .u1 = kTwoPi, .v0 = 0, .v1 = kTwoPi, .periodic_u = true};
  return make_parametric(NodeKind::ParametricCylinder, d, {r1, r2, r3}, r1 * cos(u), r2 * sin(u),
                         r3 * v);
}

Shape parametric_cone(double r1, double r2, double r3, double k, double u_max) {
  require_positive("parametric_cone", "r1", r1);
  require_positive("parametric_cone", "r2", r2);
  require_positive("parametric_cone", "r3", r3);
  require_positive("parametric_cone", "k", k);
  const double apex = k * r1 / r2;
  require(std::isfinite(u_max) && u_max > 0 && u_max <= apex * (1 + 1e-12), "parametric_cone",
          "u_max", u_max, "0 < u_max <= k r1 / r2 = " + format_number(apex));
  using namespace vars;
  const bool to_apex = u_max >= apex * (1 - 1e-12);
  ParametricDomain d{.u0 = 0,
                     .u1 = to_apex ? apex : u_max,
                     .v0 = 0,
                     .v1 = kTwoPi,
                     .periodic_v = true,
                     .pole_u1 = to_apex};
  const Expr radius = r1 - r2 * u / k;
  return make_parametric(NodeKind::ParametricCone, d, {r1, r2, r3, k}, radius * cos(v),
                         radius * sin(v), r3 * u);
}

Shape parametric_torus(double R, double r) {
  require_positive("parametric_torus", "R", R);
  require(std::isfinite(r) && r > 0 && r < R, "parametric_torus", "r", r,
          "0 < r < R = " + format_number(R) + " (a ring torus)");
  using namespace vars;
  ParametricDomain d{
      .u0 = 0, .u1 = kTwoPi, .v0 = 0, .v1 = kTwoPi, .periodic_u = true, .periodic_v = true};
  const Expr ring = R + r * cos(v);
  return make_parametric(NodeKind::ParametricTorus, d, {R, r}, ring * cos(u), ring * sin(u),
                         r * sin(v));
}

Shape parametric_seashell(double k, double thickness) {
  require_positive("parametric_seashell", "k", k);
  require(std::isfinite(thickness) && thickness >= 0, "parametric_seashell", "thickness", thickness,
          "thickness >= 0");
  using namespace vars;
  const double pi = std::numbers::pi;
  ParametricDomain d{.u0 = 0,
                     .u1 = 2 * k * pi,
                     .v0 = 0,
                     .v1 = kTwoPi,
                     .periodic_v = true,
                     .pole_u0 = true,
                     .thickness = thickness};
  const Expr g = exp(u / (2 * k * pi));  // e^(u / 2kπ)
  const Expr c2 = square(cos(v / 2));
  return make_parametric(NodeKind::ParametricSeashell, d, {k}, 2 * (1 - g) * cos(u) * c2,
                         2 * (-1 + g) * sin(u) * c2, 1 - exp(u / (k * pi)) - sin(v) + g * sin(v));
}

}  // namespace frep::model
