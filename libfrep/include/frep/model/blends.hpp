// SPDX-License-Identifier: MIT
// Blends: shapes joined with added (or removed) material along their meeting curve.
// Written in frep's sign convention (F < 0 inside), with [s]+ = max(s, 0):
//   super-elliptic union (paper eq. 12):   H = 1 - [1 - F1/d1]+^t - [1 - F2/d2]+^t
//   super-elliptic intersection:           H = [1 + F1/d1]+^t + [1 + F2/d2]+^t - 1
//   displacement (Pasko) union:            H = R∪(F1, F2) - a0 / (1 + (F1/a1)² + (F2/a2)²)
//   displacement intersection:             H = R∩(F1, F2) - a0 / (1 + (F1/a1)² + (F2/a2)²)
//   round union, radius r:       H = max(r, min(F1, F2)) - |([r - F1]+, [r - F2]+)|
//   round intersection:          H = min(-r, max(F1, F2)) + |([r + F1]+, [r + F2]+)|
//   round difference a - b:      round intersection of F1 and -F2.
// Far from the meeting curve (|F| beyond d, a or r) every blend equals the sharp operation.
// The round blends leave an exact circular fillet of radius r where the operands are signed
// distances to two perpendicular planes; at other angles, and for other fields, the fillet
// still meets both faces tangentially but is not a circular arc (its radius is approximate).
#pragma once

#include "frep/model/shape.hpp"

namespace frep::model {

/// Paper eq. 12: d1, d2 > 0 are the blend's reach into each shape, t >= 1 its exponent
/// (t = 2 a circular-like blend; the paper's handle, eq. 13, uses t = 3).
Shape super_elliptic_union(const Shape& a, const Shape& b, double d1, double d2, double t);
Shape super_elliptic_intersection(const Shape& a, const Shape& b, double d1, double d2, double t);

/// Pasko's displacement blend: a0 is the blend's amount (> 0 adds material, < 0 removes),
/// a1, a2 > 0 its reach into each operand.
Shape displacement_union(const Shape& a, const Shape& b, double a0, double a1, double a2);
Shape displacement_intersection(const Shape& a, const Shape& b, double a0, double a1, double a2);

/// Constant-radius rounds (rolling-ball-like fillets) of radius r > 0.
Shape round_union(const Shape& a, const Shape& b, double r);
Shape round_intersection(const Shape& a, const Shape& b, double r);
Shape round_difference(const Shape& a, const Shape& b, double r);

}  // namespace frep::model
