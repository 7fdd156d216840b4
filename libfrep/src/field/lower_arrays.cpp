// SPDX-License-Identifier: MIT
// The lowering of the arrays and the helical sweep. An array is folded by symmetry (one copy
// evaluated, at the nearest index) only where interval arithmetic proves its child stays in its
// sector or slab; those proofs lower and evaluate the child on their own, so they are apart
// from the node kinds of lowering.cpp.
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/interval_eval.hpp"
#include "frep/model/patterns.hpp"
#include "lowering.hpp"
#include "octant.hpp"

namespace frep::field::detail {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

// True when the child's solid provably lies where `inside_region` holds: every cell of its
// bounding box is either inside the region or proven outside the solid by interval
// arithmetic, splitting undecided cells a few times. Folding an array by symmetry is exact
// only then.
// `region` names the test of inside_region for the cache: a kind and up to four numbers.
bool Lowering::solid_within(const Shape& child,
                            const std::function<bool(const Box3&)>& inside_region,
                            const FitKey& region) {
  FitKey key = region;
  std::get<0>(key) = child.id();
  if (auto it = fits_.find(key); it != fits_.end()) return it->second;
  const bool fits = check_within(child, inside_region);
  fits_.emplace(key, fits);
  return fits;
}

bool Lowering::check_within(const Shape& child,
                            const std::function<bool(const Box3&)>& inside_region) {
  const Box3 b = bounds(child);
  if (!b.is_bounded()) return false;
  Lowering nested(options_, &fits_);  // shares the answers for arrays inside the child
  const Coords inputs = nested.inputs();
  const Reg out = nested.shape(child, inputs);
  IntervalEvaluator ev(std::make_shared<Tape>(nested.finish(out)));
  std::vector<std::pair<Box3, int>> todo{{b, 0}};
  while (!todo.empty()) {
    const auto [cell, depth] = todo.back();
    todo.pop_back();
    if (inside_region(cell) || ev.eval(cell).all_outside()) continue;
    if (depth == 5) return false;
    for (int k = 0; k < 8; ++k) todo.push_back({detail::octant(cell, k), depth + 1});
  }
  return true;
}

// Copy 0 of a polar array must stay in the wedge |angle| < half_step about +x.
bool Lowering::fits_sector(const Shape& child, double half_step) {
  if (half_step >= kPi / 2) return false;
  return solid_within(
      child,
      [half_step](const Box3& c) {
        // The wedge is convex, so a box is inside when its xy corners are.
        if (c.lo.x() <= 0) return false;
        for (double y : {c.lo.y(), c.hi.y()})
          for (double x : {c.lo.x(), c.hi.x()})
            if (std::abs(std::atan2(y, x)) >= half_step) return false;
        return true;
      },
      FitKey{nullptr, 0, half_step, 0, 0, 0});
}

Reg Lowering::polar_array(const Shape& s, const Coords& p) {
  const int n = int(s.param("n"));
  const double step = model::polar_step_deg(s) * kPi / 180;
  const bool full = s.param("angle") >= 360;
  const Shape& child = s.child(0);
  if (n == 1) return shape(child, p);
  if (options_.fold_arrays && fits_sector(child, step / 2)) {
    // Sign-exact: a point in copy k's sector can only be inside copy k. The angle is measured
    // in a frame turned by gamma so that atan2's cut falls on a sector boundary (full circle)
    // or opposite the arc's middle (partial arc), never through a copy.
    const double gamma = full ? step / 2 - kPi : step * (n - 1) / 2;
    const double cg = std::cos(gamma), sg = std::sin(gamma);
    const Reg xr = add(mulc(p.x, cg), mulc(p.y, sg)), yr = sub(mulc(p.y, cg), mulc(p.x, sg));
    const Reg theta = addc(emit(Op::Atan2, yr, xr), gamma);
    Reg k = emit(Op::Round, mulc(theta, 1 / step));
    if (!full) k = clamp(k, 0, n - 1);
    return shape(child, rotate_z_inverse(p, mulc(k, step)));
  }
  Reg r = shape(child, p);
  for (int i = 1; i < n; ++i) r = min(r, shape(child, rotate_z_inverse(p, c(i * step))));
  return r;
}

Reg Lowering::linear_array(const Shape& s, const Coords& p) {
  const int n = int(s.param("n"));
  const Vec3 step(s.param("dx"), s.param("dy"), s.param("dz"));
  const Shape& child = s.child(0);
  auto shifted = [&](Reg k) {
    return Coords{sub(p.x, mulc(k, step.x())), sub(p.y, mulc(k, step.y())),
                  sub(p.z, mulc(k, step.z()))};
  };
  if (n == 1) return shape(child, p);
  const double len = step.norm();
  const Vec3 dir = step / len;
  // Copy 0 must stay in the slab |p · dir| < len / 2.
  const bool fits =
      options_.fold_arrays && solid_within(
                                  child,
                                  [&](const Box3& c) {
                                    double lo = 0, hi = 0;
                                    for (int i = 0; i < 3; ++i) {
                                      lo += std::min(dir[i] * c.lo[i], dir[i] * c.hi[i]);
                                      hi += std::max(dir[i] * c.lo[i], dir[i] * c.hi[i]);
                                    }
                                    return lo > -len / 2 && hi < len / 2;
                                  },
                                  FitKey{nullptr, 1, dir.x(), dir.y(), dir.z(), len});
  if (options_.fold_arrays && fits) {
    const Reg t =
        add(add(mulc(p.x, dir.x() / len), mulc(p.y, dir.y() / len)), mulc(p.z, dir.z() / len));
    return shape(child, shifted(clamp(emit(Op::Round, t), 0, n - 1)));
  }
  Reg r = shape(child, p);
  for (int i = 1; i < n; ++i) r = min(r, shape(child, shifted(c(i))));
  return r;
}

Reg Lowering::helical_sweep(const Shape& s, const Coords& p) {
  const double pitch = s.param("pitch"), turns = s.param("turns");
  const Shape& profile = s.child(0);
  const Box3 b = bounds(profile);
  if (!b.is_bounded() || b.lo.x() <= 0)
    throw_out_of_range("helical_sweep", "profile x min", b.lo.x(),
                       "> 0 (the profile must lie off the axis, in x > 0)");
  if (b.size().z() >= pitch)
    throw_out_of_range("helical_sweep", "profile height", b.size().z(),
                       "< pitch = " + format_number(pitch) + " (windings must not touch)");
  const double end = 2 * kPi * turns;
  const Reg r = rho(p);
  // Angle in (0, 2π] with its only cut on the start half-plane (where the winding changes
  // anyway), so intervals stay tight across the 180° direction.
  const Reg theta = addc(emit(Op::Atan2, neg(p.y), neg(p.x)), kPi);
  // Winding index: nearest in z, limited to the windings that exist at this angle.
  const Reg lift = mulc(theta, pitch / (2 * kPi));
  Reg w = emit(Op::Round, mulc(sub(p.z, lift), 1 / pitch));
  const Reg w_max = emit(Op::Floor, mulc(sub(c(end), theta), 1 / (2 * kPi)));
  w = max(min(w, max(w_max, c(0))), c(0));
  const Reg phi = add(theta, mulc(w, 2 * kPi));
  const Reg local_z = sub(p.z, mulc(phi, pitch / (2 * kPi)));
  const Reg f = shape(profile, Coords{r, c(0), local_z});
  // Past the last angle: the distance to the end half-plane, about rho * sin(overshoot).
  const Reg over = clamp(addc(phi, -end), -kPi / 2, kPi / 2);
  return max(f, mul(r, emit(Op::Sin, over)));
}

}  // namespace frep::field::detail
