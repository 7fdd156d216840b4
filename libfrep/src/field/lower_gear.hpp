// SPDX-License-Identifier: MIT
// The fields of the gear kinds (NodeKind::InvoluteGear, NodeKind::Rack) as formulas, which the
// lowering compiles like any implicit formula (internal to frep_field).
#pragma once

#include "frep/model/expr.hpp"
#include "frep/model/shape.hpp"

namespace frep::field::detail {

/// F(x, y, z) of an InvoluteGear or Rack node, as documented in frep/model/gear.hpp.
/// Precondition: s.kind() is one of the two.
model::Expr gear_field(const model::Shape& s);

}  // namespace frep::field::detail
