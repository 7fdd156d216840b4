// SPDX-License-Identifier: MIT
// The STEP writer's side of the planning walk: the quadric forms, the check of the kinds that
// lower exactly only sometimes, and a body's mesh-based parts (no OCCT).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "plan.hpp"

namespace frep::exchange {

BrepMode parse_brep_mode(std::string_view text) {
  std::string t(text);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (t == "exact") return BrepMode::Exact;
  if (t == "mesh") return BrepMode::Mesh;
  if (t == "auto") return BrepMode::Auto;
  throw Error(ErrorCode::InvalidParameter, "step_mode",
              "step mode '" + std::string(text) + "' is not known; valid: exact, mesh, auto");
}

std::string_view to_string(BrepMode mode) {
  switch (mode) {
    case BrepMode::Exact:
      return "exact";
    case BrepMode::Mesh:
      return "mesh";
    case BrepMode::Auto:
      break;
  }
  return "auto";
}

namespace step {

using model::NodeKind;
using model::Shape;

bool is_sharp_boolean(NodeKind k) {
  return k == NodeKind::Union || k == NodeKind::Intersection || k == NodeKind::Difference ||
         k == NodeKind::RUnion || k == NodeKind::RIntersection || k == NodeKind::RDifference;
}

std::optional<QuadricForm> quadric_form(const Shape& s) {
  const auto q = s.params();  // A B C D E F G H J K
  Mat3 a;
  a << q[0], q[3], q[4], q[3], q[1], q[5], q[4], q[5], q[2];
  const Vec3 b(q[6], q[7], q[8]);
  const double k = q[9];
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(a);
  const Vec3 lam = eig.eigenvalues();  // ascending
  const Mat3 v = eig.eigenvectors();
  const double scale = lam.cwiseAbs().maxCoeff();
  const double tol = 1e-12 * scale;
  int pos = 0, neg = 0;
  for (int i = 0; i < 3; ++i) {
    if (lam[i] > tol) ++pos;
    if (lam[i] < -tol) ++neg;
  }
  // Centre from the non-zero eigen-directions; a linear term along a zero one is a paraboloid.
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    const double bi = v.col(i).dot(b);
    if (std::abs(lam[i]) > tol) {
      centre -= bi / lam[i] * v.col(i);
    } else if (std::abs(bi) > 1e-12 * (b.norm() + scale)) {
      return std::nullopt;
    }
  }
  const double k0 = k + b.dot(centre);  // F = (x - c)ᵀ A (x - c) + k0
  const double k_tol = 1e-12 * (std::abs(k) + std::abs(b.dot(centre)) + scale);
  QuadricForm f{QuadricForm::Kind::Ellipsoid, Mat3::Identity(), centre};
  if (pos == 3 && k0 < -k_tol) {
    for (int i = 0; i < 3; ++i) f.linear.col(i) = v.col(i) * std::sqrt(-k0 / lam[i]);
  } else if (pos == 2 && neg == 0 && k0 < -k_tol) {
    // lam[0] is the zero one: the cylinder's axis.
    f.kind = QuadricForm::Kind::Cylinder;
    f.linear.col(0) = v.col(1) * std::sqrt(-k0 / lam[1]);
    f.linear.col(1) = v.col(2) * std::sqrt(-k0 / lam[2]);
    f.linear.col(2) = v.col(0);
  } else if (pos == 2 && neg == 1 && std::abs(k0) <= k_tol) {
    // lam[0] < 0 is the cone's axis: λ1 a² + λ2 b² <= |λ0| c².
    f.kind = QuadricForm::Kind::Cone;
    f.linear.col(0) = v.col(1) / std::sqrt(lam[1]);
    f.linear.col(1) = v.col(2) / std::sqrt(lam[2]);
    f.linear.col(2) = v.col(0) / std::sqrt(-lam[0]);
  } else {
    return std::nullopt;
  }
  // The unit solids are symmetric in u_z, so a mirror is avoided by flipping that axis.
  if (f.linear.determinant() < 0) f.linear.col(2) = -f.linear.col(2);
  return f;
}

bool step_check(const Shape& s) {
  switch (s.kind()) {
    case NodeKind::Quadric:
      return quadric_form(s).has_value();
    case NodeKind::HelicalSweep: {
      const Box3 b = field::bounds(s.child(0));
      return b.is_bounded() && b.lo.x() > 0 && b.size().z() < s.param("pitch");
    }
    case NodeKind::BevelGear:
      return bevel_gear_lowers(s);
    case NodeKind::RoundUnion:
    case NodeKind::RoundIntersection:
    case NodeKind::RoundDifference:
      return true;
    default:
      return false;
  }
}

std::vector<MeshPart> plan_mesh_parts(const Shape& body, const std::string& name, BrepMode mode,
                                      const Box3& world) {
  const NativeMode m = mode == BrepMode::Exact  ? NativeMode::Native
                       : mode == BrepMode::Mesh ? NativeMode::Mesh
                                                : NativeMode::Auto;
  return NativePlan(body, name, Exporter::Step, m, world, &step_check).mesh_parts();
}

}  // namespace step

std::optional<std::string> first_non_exact(const model::Shape& shape) {
  if (auto k = first_non_native(shape, Exporter::Step, &step::step_check)) return k->kind;
  return std::nullopt;
}

}  // namespace frep::exchange
