// SPDX-License-Identifier: MIT
// Builders of the boolean nodes.
#include "frep/model/booleans.hpp"

#include "frep/error.hpp"

namespace frep::model {
namespace {

Shape nary(NodeKind kind, const std::vector<Shape>& shapes, std::size_t min_count) {
  if (shapes.size() < min_count)
    throw_out_of_range(std::string(info(kind).name), "count", double(shapes.size()),
                       ">= " + std::to_string(min_count) + " shapes");
  if (shapes.size() == 1) return shapes.front();
  return make_shape(kind, {}, shapes);
}

}  // namespace

Shape unite(const std::vector<Shape>& shapes) {
  return nary(NodeKind::Union, shapes, 1);
}
Shape intersect(const std::vector<Shape>& shapes) {
  return nary(NodeKind::Intersection, shapes, 1);
}
Shape subtract(const std::vector<Shape>& shapes) {
  return nary(NodeKind::Difference, shapes, 2);
}
Shape r_unite(const std::vector<Shape>& shapes) {
  return nary(NodeKind::RUnion, shapes, 1);
}
Shape r_intersect(const std::vector<Shape>& shapes) {
  return nary(NodeKind::RIntersection, shapes, 1);
}
Shape r_subtract(const std::vector<Shape>& shapes) {
  return nary(NodeKind::RDifference, shapes, 2);
}

}  // namespace frep::model
