// SPDX-License-Identifier: MIT
// Straight bevel gears and worm gearing: the standards' dimensions measured with point probes of
// the field, valid meshes, meshing pairs, and the rejected parameter sets.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "frep/error.hpp"
#include "frep/exchange/frep_reader.hpp"
#include "frep/exchange/frep_writer.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/gradient_eval.hpp"
#include "frep/field/interval_eval.hpp"
#include "frep/field/point_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model/booleans.hpp"
#include "frep/model/gear.hpp"
#include "frep/model/gear_bevel.hpp"
#include "frep/model/primitives.hpp"
#include "frep/model/transforms.hpp"
#include "frep/parts/note.hpp"
#include "frep/parts/part.hpp"
#include "util/gear_probes.hpp"
#include "util/mesh_checks.hpp"
#include "util/parts.hpp"
#include "util/rack_cut.hpp"

namespace frep {
namespace {

using model::GearProfile;
using model::Shape;
using test::crossing;
using test::deg;
using test::kPi;
using test::message_of;
using test::part_shape;
using test::Probe;

// ---------------------------------------------------------------------------------------------
// Straight bevel gears. Expected values: the standard straight bevel gear formulas (ISO 23509
// annex / the gear handbooks' table, e.g. KHK "Gear Technical Reference", standard straight
// bevel gears: d = m z, δ1 = atan(sin Σ / (z2/z1 + cos Σ)), R_e = d / (2 sin δ),
// θ_a = atan(h_a / R_e), θ_f = atan(h_f / R_e), δ_a = δ + θ_a, δ_f = δ − θ_f,
// d_a = d + 2 h_a cos δ, X = R_e cos δ − h_a sin δ), and its worked example m 3, z 20 / 40,
// Σ 90°: δ1 = 26.56505°, R_e = 67.08204, d_a1 = 65.36656, d_a2 = 122.68328, X1 = 58.65836,
// X2 = 27.31672, θ_f = 3.19960° (h_f = 3.75).

// F of a bevel gear at the point at distance R from the apex, at angle g (radians) from the
// axis (pointing from the apex to the back) and polar angle th.
struct BevelProbe {
  BevelProbe(const Shape& s, double apex) : f(s), apex(apex) {}
  double operator()(double R, double g, double th) {
    return f.polar(R * std::sin(g), th, apex - R * std::cos(g));
  }
  Probe f;
  double apex;
};

TEST(bevel_gear, DimensionsOfTheStandardStraightBevelGear) {
  const double m = 3, delta1 = std::atan2(1.0, 40.0 / 20), delta2 = deg(90) - delta1;
  EXPECT_NEAR(model::bevel_pitch_angle(20, 40, 90), 26.56505, 1e-5);
  EXPECT_NEAR(model::bevel_pitch_angle(40, 20, 90), 63.43495, 1e-5);
  // Σ = 60°, z 20 / 20: equal cones, δ = Σ / 2.
  EXPECT_NEAR(model::bevel_pitch_angle(20, 20, 60), 30, 1e-12);
  for (auto [z, delta, da, X] :
       {std::tuple{20, delta1, 65.36656, 58.65836}, std::tuple{40, delta2, 122.68328, 27.31672}}) {
    const model::BevelGear g{
        .module = m, .teeth = z, .pitch_angle = delta * 180 / kPi, .face_width = 22};
    const model::BevelGearDimensions d = model::bevel_gear_dimensions(g);
    EXPECT_NEAR(d.cone_distance, 67.08204, 1e-5);
    EXPECT_NEAR(2 * d.tip_radius, da, 1e-5);
    EXPECT_NEAR(d.crown_to_apex, X, 1e-5);
    EXPECT_NEAR(d.dedendum_angle * 180 / kPi, 3.19960, 1e-5);
    EXPECT_NEAR(d.addendum_angle, std::atan(3 / 67.08204), 1e-7);
    EXPECT_NEAR(d.tip_angle, delta + std::atan(3 / 67.08204), 1e-7);
    EXPECT_NEAR(d.root_angle, delta - deg(3.19960), 1e-7);
    EXPECT_NEAR(d.virtual_teeth, z / std::cos(delta), 1e-9);  // Tredgold: z_v = z / cos δ
  }
}

TEST(bevel_gear, ConesFacesAndToothThicknessByProbes) {
  // m 2, z 18, δ 35°, b 6: tip and root cones through the apex, heel and toe faces square to
  // the pitch cone's line at R_e and R_e − b, tooth thickness half the pitch on the pitch cone.
  const double m = 2, dl = deg(35), b = 6;
  const int z = 18;
  const model::BevelGear g{.module = m, .teeth = z, .pitch_angle = 35, .face_width = b};
  const model::BevelGearDimensions d = model::bevel_gear_dimensions(g);
  const double Re = m * z / 2 / std::sin(dl), Ri = Re - b;
  const double ta = std::atan(m / Re), tf = std::atan(1.25 * m / Re);
  BevelProbe f(model::bevel_gear(g), Re * std::cos(dl) + 1.25 * m * std::sin(dl));
  EXPECT_NEAR(d.apex_height, f.apex, 1e-12);
  const double half = kPi / z;
  // (Nearer the heel the flat back, through the heel root circle, cuts below the root cone.)
  for (double R : {Ri + 0.3, (Re + Ri) / 2, Re - 1.5}) {
    SCOPED_TRACE(R);
    // Tip cone on the tooth's centre line, root cone in the middle of a tooth space.
    EXPECT_NEAR(crossing([&](double a) { return f(R, a, 0); }, dl, dl + 2 * ta), dl + ta, 1e-9);
    EXPECT_NEAR(crossing([&](double a) { return f(R, a, half); }, dl - 2 * tf, dl), dl - tf, 1e-9);
    // The flanks on the pitch cone: the tooth spans half the pitch, centred on tooth 4.
    const double c = 4 * 2 * half;
    const double lo = crossing([&](double t) { return f(R, dl, t); }, c - half, c);
    const double hi = crossing([&](double t) { return f(R, dl, t); }, c, c + half);
    EXPECT_NEAR(hi - lo, half, 1e-9);
    EXPECT_NEAR((hi + lo) / 2, c, 1e-9);
  }
  // Along the pitch cone's line through a tooth: from the toe (R_i) to the heel (R_e).
  EXPECT_NEAR(crossing([&](double R) { return f(R, dl, 0); }, Ri - 1, Ri + 1), Ri, 1e-9);
  EXPECT_NEAR(crossing([&](double R) { return f(R, dl, 0); }, Re - 1, Re + 1), Re, 1e-9);
  // The flat back on z = 0 under the heel root circle.
  EXPECT_NEAR(crossing([&](double h) { return f.f.polar(3, 0.1, h); }, -1, 1), 0, 1e-9);
}

// The spherical involute built independently of the code under test, by rolling: the plane
// through the apex that touches the base cone (half-angle δ_b, sin δ_b = sin δ cos α: the
// plane of action holds the pitch cones' common line and is turned α about it, Tsai & Chin
// 1987) rolls without slip, and a point of its unit great circle that lay on the base cone
// when the contact line was at azimuth 0 lies, when the contact line is at azimuth t, the
// rolled base arc t·sin δ_b behind it along the great circle. Returns the point on the unit
// sphere about the apex, in the gear's axis frame (the third axis along the gear axis from the
// apex to the back).
Vec3 rolled_involute_point(double base_angle, double t) {
  const double sigma = t * std::sin(base_angle);  // great-circle arc = rolled base arc
  const Vec3 contact(std::sin(base_angle) * std::cos(t), std::sin(base_angle) * std::sin(t),
                     std::cos(base_angle));
  const Vec3 along(-std::sin(t), std::cos(t), 0);  // the great circle's direction at contact
  return std::cos(sigma) * contact - std::sin(sigma) * along;
}

double polar_of(const Vec3& u) {
  return std::atan2(std::hypot(u.x(), u.y()), u.z());
}

struct FlankCase {
  model::BevelGear gear;
  double from, to;  // the probed polar angles, as fractions of θ_a about δ
};

// Largest distance (mm) of tooth 0's upper flank from the rolled spherical involute through
// the heel pitch point at half the tooth thickness, and largest |sin| difference between δ_b
// and the axis's angle with the plane of the flank's normal through the apex, over sections
// from toe to heel.
std::pair<double, double> flank_deviation(const FlankCase& c) {
  const model::BevelGear& g = c.gear;
  const double dl = deg(g.pitch_angle), m = g.module, a = deg(g.pressure_angle);
  const double Re = m * g.teeth / 2 / std::sin(dl), Ri = Re - g.face_width;
  const double ta = std::atan(m / Re), hf = (1 + g.clearance) * m;
  const double db = std::asin(std::sin(dl) * std::cos(a));
  // ISO 23509: the tooth thickness on the heel pitch circle of radius m z / 2 is π m / 2
  // (less the backlash): half of it as an azimuth.
  const double half_thickness = (kPi * m / 2 - g.backlash) / (m * g.teeth);
  const Shape s = model::bevel_gear(g);
  const double apex = Re * std::cos(dl) + hf * std::sin(dl);
  BevelProbe f(s, apex);
  field::GradientEvaluator grad(field::compile(s));
  auto roll_to = [&](double polar) {  // the contact azimuth t where the point reaches `polar`
    double lo = 0, hi = 2;
    for (int i = 0; i < 80; ++i)
      (polar_of(rolled_involute_point(db, (lo + hi) / 2)) < polar ? lo : hi) = (lo + hi) / 2;
    return (lo + hi) / 2;
  };
  auto azimuth = [&](double t) {
    const Vec3 u = rolled_involute_point(db, t);
    return std::atan2(u.y(), u.x());
  };
  const double at_pitch = azimuth(roll_to(dl));
  double far = 0, tilt = 0;
  for (int i = 0; i <= 12; ++i) {
    const double polar = dl + ta * (c.from + (c.to - c.from) * i / 12);
    // The tooth narrows as the involute unwinds: it is |azimuth| <= ψ.
    const double psi = half_thickness - (azimuth(roll_to(polar)) - at_pitch);
    for (double R : {Ri + 0.2, (Ri + Re) / 2, Re - 0.2}) {
      const double th = crossing([&](double t) { return f(R, polar, t); }, 0, kPi / g.teeth);
      far = std::max(far, R * std::sin(polar) * std::abs(th - psi));
      const Vec3 p(R * std::sin(polar) * std::cos(th), R * std::sin(polar) * std::sin(th),
                   apex - R * std::cos(polar));
      // The involute's normal is tangent to the base: the plane through the apex spanned by
      // p and the flank's normal touches the base cone (it makes δ_b with the axis).
      const Vec3 n = (p - Vec3(0, 0, apex)).cross(grad.eval(p).gradient).normalized();
      tilt = std::max(tilt, std::abs(std::abs(n.z()) - std::sin(db)));
    }
  }
  return {far, tilt};
}

TEST(bevel_gear, FlanksAreTheSphericalInvoluteOfTheBaseCone) {
  const FlankCase cases[] = {
      {model::BevelGear{}, -0.5, 0.95},
      {model::BevelGear{.module = 2,
                        .teeth = 31,
                        .pressure_angle = 25,
                        .pitch_angle = 70,
                        .face_width = 10,
                        .backlash = 0.1},
       -0.6, 0.95},
      // z_v = 13.9, undercut: the rack cuts the involute away up to just below the pitch cone.
      {model::BevelGear{.teeth = 12, .pitch_angle = 30.5, .face_width = 3}, -0.1, 0.95},
  };
  for (const FlankCase& c : cases) {
    SCOPED_TRACE(c.gear.teeth);
    const auto [far, tilt] = flank_deviation(c);
    EXPECT_LT(far, 1e-8);   // mm
    EXPECT_LT(tilt, 1e-7);  // the flank's normal lies in a plane touching the base cone
    // Tredgold's back-cone teeth miss it by a measurable amount, so the test can tell
    // (measured: 0.0021, 0.0031 and 0.0030 mm, normals off by 0.0017-0.0020 in sine; the
    // spherical flanks: 2e-14 mm and 4e-16).
    FlankCase t = c;
    t.gear.flank = model::BevelFlank::Tredgold;
    const auto [t_far, t_tilt] = flank_deviation(t);
    EXPECT_GT(t_far, 1e-4);
    EXPECT_GT(t_tilt, 1e-3);
  }
}

TEST(bevel_gear, ToothThicknessOnTheHeelPitchCircleIsHalfThePitchLessBacklash) {
  // ISO 23509 (no thickness modification): s = π m / 2 − j on the heel pitch circle, an arc of
  // the circle of radius m z / 2 on the heel's sphere and back cone alike.
  for (double backlash : {0.0, 0.1, 0.25}) {
    const double m = 2, dl = deg(35);
    const int z = 18;
    const model::BevelGear g{
        .module = m, .teeth = z, .pitch_angle = 35, .face_width = 6, .backlash = backlash};
    const double Re = m * z / 2 / std::sin(dl);
    BevelProbe f(model::bevel_gear(g), Re * std::cos(dl) + 1.25 * m * std::sin(dl));
    const double R = Re - 1e-4, c = 3 * 2 * kPi / z;  // tooth 3
    const double lo = crossing([&](double t) { return f(R, dl, t); }, c - kPi / z, c);
    const double hi = crossing([&](double t) { return f(R, dl, t); }, c, c + kPi / z);
    EXPECT_NEAR((hi - lo) * m * z / 2, kPi * m / 2 - backlash, 1e-9) << backlash;
  }
}

TEST(bevel_gear, GradientWithinTheDocumentedBound) {
  for (const model::BevelGear& g :
       {model::BevelGear{}, model::BevelGear{.teeth = 12, .pitch_angle = 20, .face_width = 5},
        model::BevelGear{.module = 2, .teeth = 40, .pitch_angle = 75, .face_width = 12}}) {
    for (model::BevelFlank flank :
         {model::BevelFlank::SphericalInvolute, model::BevelFlank::Tredgold}) {
      model::BevelGear gf = g;
      gf.flank = flank;
      const Shape s = model::bevel_gear(gf);
      field::GradientEvaluator ev(field::compile(s));
      const Box3 region = field::bounds(s).expanded(1);
      std::mt19937 rng(11);
      std::uniform_real_distribution<double> u(0, 1);
      double largest = 0;
      for (int i = 0; i < 20000; ++i) {
        const Vec3 p =
            region.lo + (region.hi - region.lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
        largest = std::max(largest, ev.eval(p).gradient.norm());
      }
      EXPECT_LE(largest, 1.5) << g.teeth;
      EXPECT_GE(largest, 1 - 1e-9);
    }
  }
}

TEST(bevel_gear, PartMeshesValidWithinItsBounds) {
  const Shape s = part_shape("bevel_gear");
  const Box3 b = field::bounds(s);
  // Default: m 1, z 20 meshing with 20 at 90°: δ 45°, d_a = 20 + 2 cos 45°.
  EXPECT_NEAR(b.hi.x(), 10 + std::cos(deg(45)), 1e-12);
  const mesh::TriMesh m = mesh::mesh_shape(s);
  EXPECT_TRUE(test::is_valid_solid(m));
  const Box3 mb = mesh::bounding_box(m);
  EXPECT_NEAR(mb.lo.z(), 0, 0.02);
  EXPECT_NEAR(mb.hi.z(), b.hi.z(), 0.02);  // the toe's tip circle
  EXPECT_GT(mb.hi.x(), 10.5);
}

TEST(bevel_gear, RejectsAFaceWidthOverAThirdOfTheConeDistance) {
  const parts::Part* p = parts::find_part("bevel_gear");
  ASSERT_NE(p, nullptr);
  // R_e = 10 / sin 45° = 14.142: b <= 4.714.
  std::string msg = message_of([&] { parts::build(*p, {{"face_width", 5}}); });
  EXPECT_NE(msg.find("part bevel_gear: face_width = 5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face_width <= 4.714"), std::string::npos) << msg;
  msg = message_of([&] { parts::build(*p, {{"pitch_angle", 3}}); });
  EXPECT_NE(msg.find("pitch_angle = 3"), std::string::npos) << msg;
  msg = message_of([&] { parts::build(*p, {{"bore", 12}}); });
  EXPECT_NE(msg.find("bore = 12"), std::string::npos) << msg;
  msg = message_of([] { model::bevel_gear(model::BevelGear{.face_width = 15}); });
  EXPECT_NE(msg.find("face_width = 15"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cone distance"), std::string::npos) << msg;
  // pitch_angle overrides mate_teeth: 30° gives R_e = 10 / sin 30° = 20.
  const Box3 b = field::bounds(part_shape("bevel_gear", {{"pitch_angle", 30}}));
  EXPECT_NEAR(b.hi.x(), 10 + std::cos(deg(30)), 1e-12);
}

// Points of a grid over the common box inside both bodies by more than `depth`.
int bevel_common_points(const parts::Values& v, double depth) {
  const auto bodies = parts::build(*parts::find_part("bevel_gear_pair"), v);
  EXPECT_EQ(bodies.size(), 2u);
  Probe a(bodies[0].shape), b(bodies[1].shape);
  const Box3 zone = field::bounds(bodies[0].shape).intersected(field::bounds(bodies[1].shape));
  int n = 0;
  const int k = 60;
  for (int i = 0; i <= k; ++i)
    for (int j = 0; j <= k; ++j)
      for (int l = 0; l <= k; ++l) {
        const Vec3 p = zone.lo + (zone.hi - zone.lo).cwiseProduct(Vec3(i, j, l) / k);
        n += a(p.x(), p.y(), p.z()) < -depth && b(p.x(), p.y(), p.z()) < -depth;
      }
  return n;
}

TEST(bevel_gear_pair, TeethInterleaveAndCollideWhenThePinionTurnsHalfATooth) {
  for (const parts::Values& v :
       {parts::Values{}, parts::Values{{"teeth1", 13}, {"teeth2", 27}, {"shaft_angle", 70}},
        parts::Values{{"teeth1", 20}, {"teeth2", 20}, {"backlash", 0.1}}}) {
    EXPECT_EQ(bevel_common_points(v, 1e-6), 0);
    parts::Values turned = v;
    turned["phase"] = 180 / (v.count("teeth1") ? v.at("teeth1") : 16);
    EXPECT_GT(bevel_common_points(turned, 1e-3), 20);
  }
}

TEST(bevel_gear_pair, SeededRandomPairsMeshAtTheirPhaseAndCollideHalfAToothOn) {
  // Conjugate spherical involutes touch without interference at any tooth counts: tooth
  // counts and shaft angles drawn from a fixed seed.
  std::mt19937 rng(19);
  std::uniform_int_distribution<int> teeth(10, 36);
  std::uniform_real_distribution<double> shaft(60, 120);
  int tried = 0;
  while (tried < 3) {
    const int z1 = teeth(rng), z2 = teeth(rng);
    const double sigma = std::round(shaft(rng));
    const double d1 = model::bevel_pitch_angle(z1, z2, sigma);
    if (d1 < 10 || sigma - d1 < 10 || d1 > 80 || sigma - d1 > 80) continue;
    ++tried;
    SCOPED_TRACE(std::to_string(z1) + "/" + std::to_string(z2) + " at " + std::to_string(sigma));
    const parts::Values v{{"teeth1", z1}, {"teeth2", z2}, {"shaft_angle", sigma}};
    EXPECT_EQ(bevel_common_points(v, 1e-6), 0);
    parts::Values turned = v;
    turned["phase"] = 180.0 / z1;
    EXPECT_GT(bevel_common_points(turned, 1e-3), 20);
  }
}

// The least, over points of the flanks of the pinion's teeth −1, 0 and 1 (toe and heel, root
// to tip), of the wheel's field: negative when the pinion, turned by `pinion_turn` degrees
// from the interleaved phase, cuts into the wheel turned by `wheel_turn` degrees about its
// own axis (right-hand rule about the axis from the apex to its back, so that both turning
// positively roll the pitch cones on each other).
double bevel_flank_gap(parts::Values v, double pinion_turn, double wheel_turn) {
  v["phase"] = pinion_turn;
  const auto bodies = parts::build(*parts::find_part("bevel_gear_pair"), v);
  const int z1 = int(v.at("teeth1")), z2 = int(v.at("teeth2"));
  const double sigma = deg(v.at("shaft_angle")), m = 1;
  const double dl = deg(model::bevel_pitch_angle(z1, z2, v.at("shaft_angle")));
  const double Re = m * z1 / 2 / std::sin(dl), b = std::min(Re / 3, 10 * m);
  const double ta = std::atan(m / Re), tf = std::atan(1.25 * m / Re);
  const double apex = Re * std::cos(dl) + 1.25 * m * std::sin(dl);
  const Vec3 wheel_axis(std::sin(sigma), 0, -std::cos(sigma));
  const Shape turned = model::translate(
      model::rotate(model::translate(bodies[1].shape, 0, 0, -apex), wheel_axis, wheel_turn), 0, 0,
      apex);
  Probe wheel(turned);
  BevelProbe p(bodies[0].shape, apex);
  const double half = kPi / z1;
  double gap = 1e9;
  for (int k = -1; k <= 1; ++k) {
    const double c = deg(pinion_turn) + 2 * half * k;
    for (double R : {Re - b + 0.2, Re - 0.2})
      for (int i = 0; i <= 120; ++i) {
        const double polar = dl - 0.9 * tf + (0.9 * tf + 0.99 * ta) * i / 120;
        for (auto [lo, hi] : {std::pair{c, c + half}, std::pair{c - half, c}}) {
          const double th = crossing([&](double t) { return p(R, polar, t); }, lo, hi);
          gap =
              std::min(gap, wheel(R * std::sin(polar) * std::cos(th),
                                  R * std::sin(polar) * std::sin(th), apex - R * std::cos(polar)));
        }
      }
  }
  return gap;
}

// The pinion's free turn (degrees) one way (`side` ±1) from the position where the pitch
// cones have rolled by `position` pitches (pinion φ, wheel φ z1 / z2), by bisection.
double bevel_play(const parts::Values& v, double position, double side, double expected) {
  const double z1 = v.at("teeth1"), phi = position * 360 / z1, wheel = phi * z1 / v.at("teeth2");
  EXPECT_GT(bevel_flank_gap(v, phi, wheel), 0);
  double lo = 0.8 * expected, hi = 1.2 * expected;  // the gap closes between them
  for (int i = 0; i < 14; ++i)
    (bevel_flank_gap(v, phi + side * (lo + hi) / 2, wheel) > 0 ? lo : hi) = (lo + hi) / 2;
  return (lo + hi) / 2;
}

TEST(bevel_gear_pair, ThePlayIsTheBacklashOverThePitchRadiusAtEveryMeshPosition) {
  // Circular backlash j (half taken off each gear's teeth along the heel pitch circles): from
  // any position where the pitch cones have rolled on each other, the pinion turns j / (2 r_p1)
  // either way before a flank touches the wheel's. A play constant along the mesh is
  // conjugate action (no transmission error). Measured (z 16 / 32, Σ 90°, j 0.1: 0.358099°):
  // spherical involute 0.358112-0.358173° (the flanks sampled every 1/120 of their depth
  // leave up to 2e-4 of it), Tredgold up to 0.358531° at a third of a pitch.
  parts::Values v{{"teeth1", 16}, {"teeth2", 32}, {"shaft_angle", 90}, {"backlash", 0.1}};
  const double expected = v.at("backlash") / v.at("teeth1") * 180 / kPi;  // j / (2 r_p1)
  for (double position : {0.0, 1.0 / 3, 2.0 / 3})
    for (double side : {1.0, -1.0})
      EXPECT_NEAR(bevel_play(v, position, side, expected), expected, 3e-4 * expected)
          << position << " side " << side;
  // The test tells the two flanks apart: Tredgold's teeth leave a transmission error.
  v["flank"] = 1;
  const double off = std::max(std::abs(bevel_play(v, 1.0 / 3, 1, expected) - expected),
                              std::abs(bevel_play(v, 1.0 / 3, -1, expected) - expected));
  EXPECT_GT(off, 8e-4 * expected);
}

TEST(bevel_gear_pair, CommonApexAndPitchConesTouchingAlongALine) {
  // z 16 / 32, Σ 90°: δ1 = atan(1/2); the pitch cones' common line from the apex at angle
  // δ1 from the pinion's axis lies on both pitch cones: inside the pinion's tooth 0 and in
  // the middle of a wheel's tooth space, where the wheel's flanks lie either side of it.
  const auto bodies = test::build_part("bevel_gear_pair");
  ASSERT_EQ(bodies.size(), 2u);
  const model::BevelGearDimensions d1 = model::bevel_gear_dimensions(
      model::BevelGear{.teeth = 16, .pitch_angle = std::atan(0.5) * 180 / kPi, .face_width = 1});
  const double dl = std::atan(0.5), Re = 8 / std::sin(dl);
  Probe pinion(bodies[0].shape), wheel(bodies[1].shape);
  const Vec3 apex(0, 0, d1.apex_height), line(std::sin(dl), 0, -std::cos(dl));
  const Vec3 mid = apex + line * (Re - 1);
  EXPECT_LT(pinion(mid.x(), mid.y(), mid.z()), 0);
  EXPECT_GT(wheel(mid.x(), mid.y(), mid.z()), 0);
  // The wheel's axis is +x: its tooth at the line's side turned a half pitch of the wheel
  // (π/32 about x) is inside the wheel.
  const Vec3 q = mid - apex;
  const double t = kPi / 32;
  const Vec3 turned = apex + Vec3(q.x(), q.y() * std::cos(t) - q.z() * std::sin(t),
                                  q.y() * std::sin(t) + q.z() * std::cos(t));
  EXPECT_LT(wheel(turned.x(), turned.y(), turned.z()), 0);
}

// ---------------------------------------------------------------------------------------------
// Worm gearing, DIN 3975 (ISO/TR 10828) by the axial module m: d1 = q m, d_a1 = d1 + 2 m,
// d_f1 = d1 − 2 (1 + c) m (c = 0.2), p_x = π m, lead p_z = z1 p_x, tan γ = z1 / q = p_z / (π d1);
// wheel d2 = z2 m, a = (d1 + d2) / 2, throat d_a2 = d2 + 2 m.

TEST(worm, DiametersAxialThicknessAndLeadByProbes) {
  const double m = 2, q = 10, px = kPi * m, lead = 2 * px;
  Probe f(
      part_shape("worm", {{"module", m}, {"starts", 2}, {"diameter_quotient", q}, {"length", 30}}));
  const double r1 = q * m / 2;
  // A thread is centred on z = k p_x at angle 0 (both starts), a gap on (k + 1/2) p_x.
  const double zc = 2 * px;
  EXPECT_NEAR(crossing([&](double r) { return f.polar(r, 0, zc); }, r1, r1 + 2 * m), r1 + m, 1e-6);
  EXPECT_NEAR(crossing([&](double r) { return f.polar(r, 0, zc + px / 2); }, 0.5 * r1, r1),
              r1 - 1.2 * m, 1e-6);
  // Half the axial pitch of tooth on the reference cylinder, and the lead: a quarter turn on,
  // the thread stands p_z / 4 higher.
  for (double turn : {0.0, kPi / 2}) {
    const double c = zc + lead * turn / (2 * kPi);
    const double lo = crossing([&](double h) { return f.polar(r1, turn, h); }, c - px / 2, c);
    const double hi = crossing([&](double h) { return f.polar(r1, turn, h); }, c, c + px / 2);
    EXPECT_NEAR(hi - lo, px / 2, 1e-6);
    EXPECT_NEAR((hi + lo) / 2, c, 1e-6);
  }
  EXPECT_NEAR(std::atan(lead / (kPi * 2 * r1)), std::atan(2 / q), 1e-12);  // γ from z1 / q
}

TEST(worm_wheel, ThroatOuterAndRootDiametersAndTheLeadAngleAsHelix) {
  const double m = 2, q = 10;
  const int z2 = 30;
  const Shape s =
      part_shape("worm_wheel", {{"module", m}, {"teeth", z2}, {"diameter_quotient", q}});
  Probe f(s);
  const double r2 = z2 * m / 2, b2 = 2 * m * std::sqrt(q + 1);  // face width by the usual rule
  EXPECT_NEAR(field::bounds(s).hi.z(), b2, 1e-9);
  // Tooth 0 turns by h tan γ / r2 at height h (a helix of the lead angle, tan γ = 1 / q).
  auto centre = [&](double h) { return h * (1 / q) / r2; };
  // The throat: the tip at mid face is d_a2 / 2 = r2 + m; at the faces the outer diameter
  // d_a2 + m.
  EXPECT_NEAR(
      crossing([&](double r) { return f.polar(r, centre(b2 / 2), b2 / 2); }, r2, r2 + 3 * m),
      r2 + m, 1e-6);
  EXPECT_NEAR(crossing([&](double r) { return f.polar(r, centre(0.01), 0.01); }, r2, r2 + 3 * m),
              r2 + 1.5 * m, 1e-6);
  // Root d_f2 = d2 − 2 (1 + c) m in the middle of a tooth space.
  const double space = kPi / z2 + centre(b2 / 2);
  EXPECT_NEAR(crossing([&](double r) { return f.polar(r, space, b2 / 2); }, r2 - 2 * m, r2),
              r2 - 1.2 * m, 1e-6);
  // Between the worm's tip (d_a1 / 2 about its axis, at a = (d1 + d2) / 2) and the wheel's
  // root: the bottom clearance c m.
  const double a = (q * m + z2 * m) / 2;
  EXPECT_NEAR(a - (r2 - 1.2 * m) - (q * m / 2 + m), 0.2 * m, 1e-12);
  EXPECT_TRUE(test::is_valid_solid(mesh::mesh_shape(s)));
}

// DIN 3975's tip half a module above the throat makes wheels of few teeth pointed: their tip is
// lowered towards the throat, keeping a land, and the throat still cuts it in the middle.
TEST(worm_wheel, FewTeethKeepATipLand) {
  const double m = 1, q = 10;
  for (const int z2 : {10, 13, 16}) {
    SCOPED_TRACE(z2);
    const Shape s = part_shape("worm_wheel", {{"teeth", z2}});
    Probe f(s);
    const double r2 = z2 * m / 2, b2 = 2 * m * std::sqrt(q + 1);
    auto centre = [&](double h) { return h * (1 / q) / r2; };
    const double tip =
        crossing([&](double r) { return f.polar(r, centre(0.01), 0.01); }, r2, r2 + 3 * m);
    EXPECT_GT(tip, r2 + 1.05 * m);
    EXPECT_LT(tip, r2 + 1.5 * m);
    EXPECT_NEAR(
        crossing([&](double r) { return f.polar(r, centre(b2 / 2), b2 / 2); }, r2, r2 + 3 * m),
        r2 + m, 1e-6);
    // A land of 0.01 m: the tooth is still solid just inside the tip circle, on either side
    // of its centre line by 0.004 m.
    for (const double side : {-1.0, 1.0})
      EXPECT_LT(f.polar(tip - 1e-4, centre(0.01) + side * 0.004 * m / tip, 0.01), 0);
  }
  // 30 teeth keep the standard tip.
  const Shape s = part_shape("worm_wheel", {{"teeth", 30}});
  Probe f(s);
  EXPECT_NEAR(crossing([&](double r) { return f.polar(r, 0.01 * 0.1 / 15, 0.01); }, 15, 18), 16.5,
              1e-6);
}

}  // namespace
}  // namespace frep
