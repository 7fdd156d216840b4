// SPDX-License-Identifier: MIT
// The radial deep-groove ball bearing of the parts catalogue (paper fig. 10-13): its ISO 15
// boundary dimensions by trade size and the derived geometry, for the part, its tests and the
// exporters.
#pragma once

#include <optional>
#include <span>

#include "frep/parts/part.hpp"

namespace frep::parts {

/// Boundary dimensions of a radial bearing (ISO 15), mm.
struct BearingSize {
  int trade_size = 0;  ///< e.g. 6204
  double d = 0;        ///< bore
  double D = 0;        ///< outside diameter
  double B = 0;        ///< width
};

/// The tabulated sizes: 6000-6010, 6200-6210, 6300-6310 and the miniature 623-629 (with 608).
std::span<const BearingSize> iso15_sizes();
/// The size of `trade_size`, or empty.
std::optional<BearingSize> find_iso15_size(int trade_size);

/// The geometry part `ball_bearing` builds from its parameters (all mm). The bearing stands on
/// z = 0 with its axis along +z; the balls' centres lie on the pitch circle at z = B / 2.
struct BallBearingGeometry {
  double d = 0, D = 0, B = 0;  ///< bore, outside diameter, width
  int balls = 0;               ///< ball count
  double ball_diameter = 0;
  double clearance = 0;      ///< gap between a ball and each groove, along the groove's radius
  double pitch_radius = 0;   ///< (d + D) / 4
  double groove_radius = 0;  ///< ball_diameter / 2 + clearance, a torus about the pitch circle
  double inner_land = 0;     ///< outer radius of the inner race: pitch_radius - 0.3 ball_diameter
  double outer_land = 0;     ///< inner radius of the outer race: pitch_radius + 0.3 ball_diameter
  int cage = 0;              ///< 0 none, 1 POM, 2 brass
  int ball_material = 0;     ///< 0 bearing steel, 1 silicon nitride
};

/// The geometry of `values` (every parameter of part ball_bearing, as complete() returns them).
/// Throws Error(InvalidParameter) naming the parameter and its valid range for an unknown
/// trade size, D <= d, a ball that does not fit between the races or across the width, or more
/// balls than the pitch circle holds.
BallBearingGeometry ball_bearing_geometry(const Values& values);

}  // namespace frep::parts
