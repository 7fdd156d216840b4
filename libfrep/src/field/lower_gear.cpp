// SPDX-License-Identifier: MIT
// Fields of the involute gear and the rack: the exact tooth profile of gear_geometry.hpp,
// folded onto one tooth, with the root fillet as a constant-radius round.
#include "lower_gear.hpp"

#include <cmath>
#include <numbers>

#include "frep/model/gear.hpp"

namespace frep::field::detail {
namespace {

using model::Expr;
constexpr double kPi = std::numbers::pi;

// round_union(a, b, r) of blends.hpp: max(r, min(a, b)) − ‖([r − a]+, [r − b]+)‖; min for r = 0.
Expr round_union(const Expr& a, const Expr& b, double r) {
  if (r <= 0) return model::min(a, b);
  const Expr pa = model::max(Expr(r) - a, 0.0), pb = model::max(Expr(r) - b, 0.0);
  return model::max(Expr(r), model::min(a, b)) - model::sqrt(pa * pa + pb * pb);
}

Expr slab(const Expr& v, double lo, double hi) {
  return model::abs(v - (lo + hi) / 2) - (hi - lo) / 2;
}

Expr gear(const model::Shape& s) {
  using namespace model::vars;
  const model::GearProfile g = model::gear_profile(s);
  const model::GearDimensions d = model::gear_dimensions(g);
  const double t = s.param("thickness");
  const double k = std::tan(s.param("helix_angle") * kPi / 180) / d.pitch_radius;
  const double rb = d.base_radius, step = d.pitch_angle;
  const Expr r = model::sqrt(x * x + y * y);
  Expr theta = model::atan2(y, x);
  if (k != 0) theta = theta - k * (s.param("herringbone") != 0 ? model::abs(z - t / 2) : z);
  // Fold onto tooth 0 and mirror: 0 <= u <= π/z.
  const Expr u = model::abs(model::mod(theta + step / 2, step) - step / 2);
  // ψ(r) through the roll angle τ = tan φ = sqrt(r² − r_b²)/r_b, inv φ = τ − atan τ (no acos,
  // whose derivative is infinite on the base circle).
  const Expr roll = model::sqrt(model::max(r * r - rb * rb, 0.0)) / rb;
  const Expr psi = d.base_half_angle - (roll - model::atan(roll));
  const Expr flank = model::min(r, rb) * (u - psi);
  const Expr tooth = model::max(flank, r - d.tip_radius);
  const Expr f2 = round_union(tooth, r - d.root_radius, d.fillet_radius);
  return model::max(f2, slab(z, 0, t));
}

Expr rack(const model::Shape& s) {
  using namespace model::vars;
  const model::RackProfile rp = model::rack_profile(s);
  const model::RackDimensions d = model::rack_dimensions(rp);
  const double tn = std::tan(d.pressure_angle), cs = std::cos(d.pressure_angle);
  const Expr u = model::abs(model::mod(x, d.pitch) - d.pitch / 2);
  const Expr Y = y - d.pitch_line;
  const Expr flank = (u - d.tooth_thickness / 2 + Y * tn) * cs;
  const Expr tooth = model::max(flank, y - d.tip_line);
  const Expr f2 = round_union(tooth, y - d.root_line, d.fillet_radius);
  return model::max(model::max(f2, -y),
                    model::max(slab(x, 0, d.length), slab(z, 0, s.param("thickness"))));
}

}  // namespace

model::Expr gear_field(const model::Shape& s) {
  return s.kind() == model::NodeKind::Rack ? rack(s) : gear(s);
}

}  // namespace frep::field::detail
