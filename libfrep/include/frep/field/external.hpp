// SPDX-License-Identifier: MIT
// ExternalField: a field the tape cannot express as arithmetic (e.g. the distance to a
// tessellated parametric surface). A tape calls it through Op::External.
#pragma once

#include <utility>

#include "frep/field/interval.hpp"
#include "frep/geometry.hpp"

namespace frep::field {

class ExternalField {
 public:
  virtual ~ExternalField() = default;
  /// F at p. Must be thread-safe (const) and never NaN.
  virtual double value(const Vec3& p) const = 0;
  /// The Lipschitz bound of value(); the default interval() relies on it.
  virtual double lipschitz() const { return 1.0; }
  /// Sound bounds of F over `box`; default: value(centre) ± lipschitz() · half-diagonal.
  virtual Interval interval(const Box3& box) const;
  /// ∇F at p; default: central differences.
  virtual Vec3 gradient(const Vec3& p) const;
  /// F and ∇F at p together; default: value() and gradient(). A field whose two share one
  /// costly query (a closest point) answers both from it.
  virtual std::pair<double, Vec3> value_and_gradient(const Vec3& p) const {
    return {value(p), gradient(p)};
  }
  /// A box holding the solid (where F < 0).
  virtual Box3 bounds() const = 0;
};

}  // namespace frep::field
