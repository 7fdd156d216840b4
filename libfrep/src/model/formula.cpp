// SPDX-License-Identifier: MIT
// Builders of formula shapes (implicit and explicit).
#include "frep/model/formula.hpp"

#include <cmath>

#include "frep/error.hpp"

namespace frep::model {
namespace {

void require_no_uv(const Expr& e, const char* owner) {
  if (uses_variable(e, Var::U) || uses_variable(e, Var::V))
    throw Error(ErrorCode::InvalidParameter, "F",
                std::string(owner) + ": the formula uses u or v; valid: x, y, z and parameters");
}

}  // namespace

Shape implicit(const Expr& F, const Box3& bounds) {
  require_no_uv(F, "implicit");
  if (bounds.is_empty())
    throw Error(ErrorCode::InvalidParameter, "bounds",
                "implicit: bounds box is empty; valid: lo <= hi on every axis");
  return make_shape(NodeKind::Implicit, {}, {}, {F}, bounds);
}

Shape explicit_shape(const Expr& f, double x0, double x1, double y0, double y1, double base) {
  require_no_uv(f, "explicit");
  if (uses_variable(f, Var::Z))
    throw Error(ErrorCode::InvalidParameter, "f",
                "explicit: z = f(x, y) must not use z; valid: x, y and parameters");
  require(std::isfinite(x0), "explicit", "x0", x0, "finite");
  require(std::isfinite(y0), "explicit", "y0", y0, "finite");
  require(std::isfinite(x1) && x1 > x0, "explicit", "x1", x1, "x1 > x0 = " + format_number(x0));
  require(std::isfinite(y1) && y1 > y0, "explicit", "y1", y1, "y1 > y0 = " + format_number(y0));
  require(std::isfinite(base), "explicit", "base", base, "finite");
  return make_shape(NodeKind::Explicit, {x0, x1, y0, y1, base}, {}, {f});
}

}  // namespace frep::model
