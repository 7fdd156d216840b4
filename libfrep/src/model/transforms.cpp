// SPDX-License-Identifier: MIT
// Builders of the transform nodes and their matrices.
#include "frep/model/transforms.hpp"

#include <cmath>
#include <numbers>

#include "frep/error.hpp"

namespace frep::model {
namespace {

// Rejects maps that collapse space: the field of their image would be undefined.
void require_invertible(const Mat4& m, const char* owner, const char* param, double shown) {
  const double det = m.topLeftCorner<3, 3>().determinant();
  const double scale = m.topLeftCorner<3, 3>().cwiseAbs().maxCoeff();
  require(std::isfinite(det) && std::abs(det) > 1e-12 * std::max(1.0, std::pow(scale, 3)), owner,
          param, shown, "an invertible map (non-zero determinant)");
}

}  // namespace

bool is_transform(NodeKind k) {
  return k == NodeKind::Translate || k == NodeKind::Rotate || k == NodeKind::Scale ||
         k == NodeKind::Shear || k == NodeKind::Affine;
}

Shape translate(const Shape& s, const Vec3& t) {
  require(t.allFinite(), "translate", "offset", t.norm(), "finite");
  return make_shape(NodeKind::Translate, {t.x(), t.y(), t.z()}, {s});
}

Shape rotate(const Shape& s, const Vec3& axis, double angle_deg) {
  const double len = axis.norm();
  require(std::isfinite(len) && len > 0, "rotate", "axis", len, "a non-zero axis (length shown)");
  require(std::isfinite(angle_deg), "rotate", "angle", angle_deg, "finite degrees");
  const Vec3 a = axis / len;
  return make_shape(NodeKind::Rotate, {a.x(), a.y(), a.z(), angle_deg}, {s});
}

Shape scale(const Shape& s, const Vec3& f) {
  const char* names[] = {"sx", "sy", "sz"};
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(f[i]) && f[i] != 0, "scale", names[i], f[i], "non-zero and finite");
  return make_shape(NodeKind::Scale, {f.x(), f.y(), f.z()}, {s});
}

Shape shear(const Shape& s, double xy, double xz, double yx, double yz, double zx, double zy) {
  const double p[] = {xy, xz, yx, yz, zx, zy};
  const char* names[] = {"xy", "xz", "yx", "yz", "zx", "zy"};
  for (int i = 0; i < 6; ++i) require(std::isfinite(p[i]), "shear", names[i], p[i], "finite");
  Shape out = make_shape(NodeKind::Shear, {xy, xz, yx, yz, zx, zy}, {s});
  require_invertible(transform_matrix(out), "shear", "xy", xy);
  return out;
}

Shape affine(const Shape& s, const Mat4& m) {
  require(m.allFinite(), "affine", "matrix", m.cwiseAbs().maxCoeff(), "finite entries");
  const bool affine_row = m(3, 0) == 0 && m(3, 1) == 0 && m(3, 2) == 0 && m(3, 3) == 1;
  if (!affine_row)
    throw Error(ErrorCode::InvalidParameter, "matrix",
                "affine: bottom row must be (0 0 0 1) (a projective matrix is not affine)");
  require_invertible(m, "affine", "matrix", m.topLeftCorner<3, 3>().determinant());
  std::vector<double> p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) p.push_back(m(r, c));
  return make_shape(NodeKind::Affine, std::move(p), {s});
}

Mat4 transform_matrix(const Shape& s) {
  const auto p = s.params();
  Mat4 m = Mat4::Identity();
  switch (s.kind()) {
    case NodeKind::Translate:
      m.block<3, 1>(0, 3) = Vec3(p[0], p[1], p[2]);
      break;
    case NodeKind::Rotate:
      m.topLeftCorner<3, 3>() =
          Eigen::AngleAxisd(p[3] * std::numbers::pi / 180, Vec3(p[0], p[1], p[2])).matrix();
      break;
    case NodeKind::Scale:
      m.diagonal().head<3>() = Vec3(p[0], p[1], p[2]);
      break;
    case NodeKind::Shear:
      m(0, 1) = p[0], m(0, 2) = p[1], m(1, 0) = p[2], m(1, 2) = p[3], m(2, 0) = p[4],
           m(2, 1) = p[5];
      break;
    case NodeKind::Affine:
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = p[std::size_t(r * 4 + c)];
      break;
    default:
      throw Error(ErrorCode::InvalidParameter, "shape",
                  "transform_matrix: " + std::string(s.kind_name()) + " is not a transform");
  }
  return m;
}

}  // namespace frep::model
