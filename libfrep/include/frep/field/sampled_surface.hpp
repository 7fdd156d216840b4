// SPDX-License-Identifier: MIT
// SampledSurface: the field of a triangulated surface — the way a parametric surface with no
// exact implicit form enters the field world (its triangles from parametric_tessellation.hpp).
// Signed distance for a closed surface (sign from angle-weighted pseudo-normals), unsigned
// distance for an open one. An AABB tree keeps a query logarithmic in the triangle count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "frep/field/external.hpp"
#include "frep/geometry.hpp"

namespace frep::field {

class SampledSurface final : public ExternalField {
 public:
  /// `vertices` and counter-clockwise (seen from outside) `triangles`. When `closed`, the mesh
  /// must be closed and consistently oriented; value() is then a signed distance (< 0 inside).
  /// Otherwise value() is the unsigned distance. Zero-area triangles are allowed but add
  /// nothing to the pseudo-normals, so a closed mesh should be free of them for a reliable
  /// sign. Builds the tree in O(n log n). Throws Error(InvalidParameter) on an empty mesh, a
  /// non-finite vertex or an index out of range.
  SampledSurface(std::vector<Vec3> vertices, std::vector<std::array<std::uint32_t, 3>> triangles,
                 bool closed);
  ~SampledSurface() override;

  /// Distance (mm) from p to the nearest triangle; negative inside when closed(). Never NaN;
  /// +infinity for a non-finite p.
  double value(const Vec3& p) const override;
  /// value(centre) ± half-diagonal (Lipschitz 1), slightly widened for rounding.
  Interval interval(const Box3& box) const override;
  /// Unit direction away from the nearest surface point (toward outside when closed()); the
  /// pseudo-normal of the nearest feature when p lies on the surface.
  Vec3 gradient(const Vec3& p) const override;
  /// value() and gradient() from one closest-point query.
  std::pair<double, Vec3> value_and_gradient(const Vec3& p) const override;
  /// The box of the vertices.
  Box3 bounds() const override;
  /// True when value() is a signed distance.
  bool closed() const { return closed_; }

 private:
  struct Tree;
  struct Hit;
  double value_at(const Vec3& p, const Hit& hit) const;
  Vec3 gradient_at(const Vec3& p, const Hit& hit) const;
  std::unique_ptr<Tree> tree_;
  bool closed_;
};

}  // namespace frep::field
