// SPDX-License-Identifier: MIT
// Which model nodes lower to an exact BRep, and the plan of a body's mesh-based parts (no OCCT).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/model/patterns.hpp"
#include "frep/model/transforms.hpp"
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

namespace {

constexpr double kPi = 3.14159265358979323846;

Mat4 rotation_z(double deg) {
  const double a = deg * kPi / 180;
  Mat4 m = Mat4::Identity();
  m(0, 0) = std::cos(a);
  m(0, 1) = -std::sin(a);
  m(1, 0) = std::sin(a);
  m(1, 1) = std::cos(a);
  return m;
}

}  // namespace

bool is_sharp_boolean(NodeKind k) {
  return k == NodeKind::Union || k == NodeKind::Intersection || k == NodeKind::Difference;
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

bool kind_is_exact(const Shape& s) {
  switch (s.kind()) {
    case NodeKind::Sphere:
    case NodeKind::Ellipsoid:
    case NodeKind::Box:
    case NodeKind::Cylinder:
    case NodeKind::Cone:
    case NodeKind::Torus:
    case NodeKind::HalfSpace:
    case NodeKind::Union:
    case NodeKind::Intersection:
    case NodeKind::Difference:
    case NodeKind::Translate:
    case NodeKind::Rotate:
    case NodeKind::Scale:
    case NodeKind::Shear:
    case NodeKind::Affine:
    case NodeKind::PolarArray:
    case NodeKind::LinearArray:
    case NodeKind::InvoluteGear:
    case NodeKind::Rack:
    // Exact when the operands meet at right angles (a rolling-ball fillet); the lowering
    // checks that and refuses otherwise.
    case NodeKind::RoundUnion:
    case NodeKind::RoundIntersection:
    case NodeKind::RoundDifference:
      return true;
    case NodeKind::Quadric:
      return quadric_form(s).has_value();
    case NodeKind::HelicalSweep: {
      const Box3 b = field::bounds(s.child(0));
      return b.is_bounded() && b.lo.x() > 0 && b.size().z() < s.param("pitch");
    }
    default:
      return false;
  }
}

Box3 child_world(const Shape& s, std::size_t i, const Box3& world) {
  if (model::is_transform(s.kind())) {
    return transform_box(model::transform_matrix(s).inverse(), world);
  }
  switch (s.kind()) {
    case NodeKind::PolarArray: {
      const int n = int(s.param("n"));
      const double step = model::polar_step_deg(s);
      Box3 out = Box3::empty();
      for (int k = 0; k < n; ++k) out = out.united(transform_box(rotation_z(-k * step), world));
      return out;
    }
    case NodeKind::LinearArray: {
      const int n = int(s.param("n"));
      const Vec3 step(s.param("dx"), s.param("dy"), s.param("dz"));
      Box3 out = Box3::empty();
      for (int k = 0; k < n; ++k) out = out.united(Box3{world.lo - k * step, world.hi - k * step});
      return out;
    }
    case NodeKind::HelicalSweep: {
      const Box3 b = field::bounds(s.child(i));
      return b.expanded(0.05 * b.size().maxCoeff() + 1);
    }
    default:
      return world;
  }
}

Box3 body_world(const Shape& body, const std::string& name) {
  const Box3 b = field::bounds(body);
  if (!b.is_bounded()) {
    throw Error(ErrorCode::Unsupported, name,
                "step: body '" + name + "' is unbounded; intersect it with a box to export it");
  }
  return b.expanded(0.05 * b.size().maxCoeff() + 1);
}

namespace {

class Planner {
 public:
  bool exact(const Shape& s) {
    if (auto it = exact_.find(s.id()); it != exact_.end()) return it->second;
    bool e = kind_is_exact(s);
    for (const Shape& c : s.children()) e = exact(c) && e;
    exact_[s.id()] = e;
    return e;
  }

  // Something below lowers exactly and only sharp booleans, transforms and arrays lie between.
  bool has_exact_part(const Shape& s) {
    if (exact(s)) return true;
    if (!passes_through(s.kind())) return false;
    for (const Shape& c : s.children())
      if (has_exact_part(c)) return true;
    return false;
  }

  void split(const Shape& s, const Box3& world, std::vector<MeshPart>& out) {
    if (exact(s)) return;
    if (passes_through(s.kind()) && has_exact_part(s)) {
      for (std::size_t i = 0; i < s.children().size(); ++i)
        split(s.child(i), child_world(s, i, world), out);
      return;
    }
    out.push_back({s, world});
  }

 private:
  static bool passes_through(NodeKind k) {
    return is_sharp_boolean(k) || model::is_transform(k) || k == NodeKind::PolarArray ||
           k == NodeKind::LinearArray;
  }
  std::map<const model::Node*, bool> exact_;
};

}  // namespace

std::vector<MeshPart> plan_mesh_parts(const Shape& body, const std::string& name, BrepMode mode,
                                      const Box3& world) {
  if (mode == BrepMode::Mesh) return {{body, world}};
  if (mode == BrepMode::Exact) {
    if (auto k = first_non_exact(body)) {
      throw Error(ErrorCode::Unsupported, name,
                  "step: body '" + name + "' is not analytic: node kind '" + *k +
                      "' has no exact lowering; use --step-mode auto or mesh");
    }
    return {};
  }
  Planner p;
  std::vector<MeshPart> out;
  p.split(body, world, out);
  return out;
}

}  // namespace step

std::optional<std::string> first_non_exact(const model::Shape& shape) {
  std::set<const model::Node*> seen;
  std::function<std::optional<std::string>(const model::Shape&)> walk =
      [&](const model::Shape& s) -> std::optional<std::string> {
    if (!seen.insert(s.id()).second) return std::nullopt;
    if (!step::kind_is_exact(s)) return std::string(s.kind_name());
    for (const auto& c : s.children())
      if (auto k = walk(c)) return k;
    return std::nullopt;
  };
  return walk(shape);
}

}  // namespace frep::exchange
