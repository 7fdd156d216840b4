// SPDX-License-Identifier: MIT
// Builder of the helical sweep.
#include "frep/model/sweep.hpp"

#include <cmath>

#include "frep/error.hpp"

namespace frep::model {

Shape helical_sweep(const Shape& profile, double pitch, double turns) {
  require(std::isfinite(pitch) && pitch > 0, "helical_sweep", "pitch", pitch, "pitch > 0");
  require(std::isfinite(turns) && turns > 0 && turns <= 10000, "helical_sweep", "turns", turns,
          "0 < turns <= 10000");
  // The profile's fit (x > 0, height below the pitch) needs its bounds, which the field layer
  // computes; compile() checks it.
  return make_shape(NodeKind::HelicalSweep, {pitch, turns}, {profile});
}

}  // namespace frep::model
