// SPDX-License-Identifier: MIT
// Builders of the gear and rack nodes.
#include "frep/model/gear.hpp"

#include <cmath>
#include <numbers>

#include "frep/error.hpp"

namespace frep::model {

Shape involute_gear(const GearProfile& g, double thickness, double helix_angle, bool herringbone) {
  gear_dimensions(g);  // validates the profile
  require(std::isfinite(thickness) && thickness > 0 && thickness <= 1e5, "gear", "thickness",
          thickness, "0 < thickness <= 100000");
  require(std::isfinite(helix_angle) && std::abs(helix_angle) <= 45, "gear", "helix_angle",
          helix_angle, "[-45, 45]");
  return make_shape(NodeKind::InvoluteGear,
                    {g.module, double(g.teeth), g.pressure_angle, g.shift, g.backlash, g.clearance,
                     thickness, helix_angle, herringbone ? 1.0 : 0.0, g.fillet});
}

Shape rack(const RackProfile& r, double thickness) {
  rack_dimensions(r);
  require(std::isfinite(thickness) && thickness > 0 && thickness <= 1e5, "rack", "thickness",
          thickness, "0 < thickness <= 100000");
  return make_shape(NodeKind::Rack, {r.module, double(r.teeth), r.pressure_angle, r.backlash,
                                     r.clearance, thickness, r.height, r.fillet});
}

GearProfile gear_profile(const Shape& s) {
  if (s.kind() != NodeKind::InvoluteGear)
    throw Error(ErrorCode::InvalidParameter, "shape",
                "gear_profile: " + std::string(s.kind_name()) + " is not an involute_gear");
  const auto P = s.params();
  return {P[0], int(P[1]), P[2], P[3], P[4], P[5], P[9]};
}

RackProfile rack_profile(const Shape& s) {
  if (s.kind() != NodeKind::Rack)
    throw Error(ErrorCode::InvalidParameter, "shape",
                "rack_profile: " + std::string(s.kind_name()) + " is not a rack");
  const auto P = s.params();
  return {P[0], int(P[1]), P[2], P[3], P[4], P[6], P[7]};
}

double gear_twist(const Shape& s, double z) {
  const GearProfile g = gear_profile(s);
  const double t = s.param("thickness"), beta = s.param("helix_angle") * std::numbers::pi / 180;
  const double k = std::tan(beta) / (g.module * g.teeth / 2);
  return s.param("herringbone") != 0 ? k * std::abs(z - t / 2) : k * z;
}

}  // namespace frep::model
