// SPDX-License-Identifier: MIT
// Builders of offset and shell.
#include "frep/model/modifiers.hpp"

#include <cmath>

#include "frep/error.hpp"

namespace frep::model {

Shape offset(const Shape& s, double d) {
  require(std::isfinite(d), "offset", "d", d, "finite");
  return make_shape(NodeKind::Offset, {d}, {s});
}

Shape shell(const Shape& s, double t) {
  require(std::isfinite(t) && t > 0, "shell", "t", t, "t > 0");
  return make_shape(NodeKind::Shell, {t}, {s});
}

}  // namespace frep::model
