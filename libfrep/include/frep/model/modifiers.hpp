// SPDX-License-Identifier: MIT
// Modifiers of one shape: offset and shell.
#pragma once

#include "frep/model/shape.hpp"

namespace frep::model {

/// Grows the solid by d mm (shrinks for d < 0): F - d. A true offset when F is a distance.
Shape offset(const Shape& s, double d);

/// Hollows the solid, keeping a wall of thickness t > 0 inside its surface: max(F, -(F + t)).
Shape shell(const Shape& s, double t);

}  // namespace frep::model
