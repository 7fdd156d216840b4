// SPDX-License-Identifier: MIT
// to_brep / brep_string: exact lowering of each analytic kind (volume, placement, face types),
// mesh-based bodies within their error, the modes and the face budget.
#include "frep/exchange/brep.hpp"

#include <gtest/gtest.h>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <TopExp_Explorer.hxx>

#include <cmath>
#include <numbers>
#include <random>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"
#include "frep/model/gear.hpp"
#include "frep/model/gear_bevel.hpp"
#include "frep/parts/part.hpp"
#include "frep/parts/samples.hpp"
#include "step_read.hpp"
// White box: the writer's check of an exact BRep against its model (a private header).
#include "../../libfrep/src/exchange/step/occt.hpp"
#include "util/gear_area.hpp"

namespace frep::exchange {
namespace {

using namespace frep::model;
constexpr double kPi = 3.14159265358979323846;

test::ReadShape exact_brep(const Shape& s) {
  BrepOptions o;
  o.mode = BrepMode::Exact;
  return test::read_brep(brep_string(s, o));
}

void expect_box(const Box3& b, const Vec3& lo, const Vec3& hi, double tol = 1e-3) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.lo[i], lo[i], tol) << "axis " << i;
    EXPECT_NEAR(b.hi[i], hi[i], tol) << "axis " << i;
  }
}

void expect_volume(double got, double want) {
  EXPECT_NEAR(got, want, 1e-3 * want) << "relative error " << (got - want) / want;
}

TEST(ToBrep, SphereIsOneSphericalFace) {
  const auto r = exact_brep(sphere(5));
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 1u);
  expect_volume(r.volume, 4.0 / 3 * kPi * 125);
  EXPECT_EQ(r.face_types.at("sphere"), 1u);
  expect_box(r.bbox, Vec3(-5, -5, -5), Vec3(5, 5, 5));
}

TEST(ToBrep, PrimitivesKeepTheirPlacement) {
  const auto cyl = exact_brep(cylinder(2, 12));  // stands on z = 0
  expect_volume(cyl.volume, kPi * 4 * 12);
  expect_box(cyl.bbox, Vec3(-2, -2, 0), Vec3(2, 2, 12));
  EXPECT_EQ(cyl.face_types.at("cylinder"), 1u);

  const auto frustum = exact_brep(truncated_cone(4, 2, 3));
  expect_volume(frustum.volume, kPi * 3 / 3 * (16 + 8 + 4));
  expect_box(frustum.bbox, Vec3(-4, -4, 0), Vec3(4, 4, 3));
  EXPECT_EQ(frustum.face_types.at("cone"), 1u);

  const auto cone_r = exact_brep(cone(3, 5));
  expect_volume(cone_r.volume, kPi * 9 * 5 / 3);
  expect_box(cone_r.bbox, Vec3(-3, -3, 0), Vec3(3, 3, 5));

  const auto tor = exact_brep(torus(10, 2));
  expect_volume(tor.volume, 2 * kPi * kPi * 10 * 4);
  expect_box(tor.bbox, Vec3(-12, -12, -2), Vec3(12, 12, 2));
  EXPECT_EQ(tor.face_types.at("torus"), 1u);

  const auto bx = exact_brep(box(2, 4, 6));  // centred
  expect_volume(bx.volume, 48);
  expect_box(bx.bbox, Vec3(-1, -2, -3), Vec3(1, 2, 3));
  EXPECT_EQ(bx.face_types.at("plane"), 6u);

  BrepOptions o;
  o.mode = BrepMode::Exact;
  const std::string ell_text = brep_string(ellipsoid(3, 4, 5), o);
  const auto ell = test::read_brep(ell_text);
  EXPECT_TRUE(ell.valid);
  expect_volume(ell.volume, 4.0 / 3 * kPi * 60);
  expect_box(ell.bbox, Vec3(-3, -4, -5), Vec3(3, 4, 5), 0.03);
  // The vertices of the ellipsoid lie on the B-spline surface itself.
  for (const Vec3& p : {Vec3(-3, 0, 0), Vec3(3, 0, 0), Vec3(0, -4, 0), Vec3(0, 0, 5)})
    EXPECT_LT(test::distance_to_brep(ell_text, p), 1e-6) << p.transpose();
}

TEST(ToBrep, TransformsMoveTheSolid) {
  // A cylinder laid along +x by a rotation about y, then moved.
  const auto r = exact_brep(translate(rotate(cylinder(1, 10), Vec3::UnitY(), 90), 5, 0, 1));
  expect_volume(r.volume, kPi * 10);
  expect_box(r.bbox, Vec3(5, -1, 0), Vec3(15, 1, 2));
  // A non-uniform scale of a sphere is an ellipsoid; a shear keeps the volume.
  const auto s = exact_brep(scale(sphere(1), Vec3(2, 3, 4)));
  expect_volume(s.volume, 4.0 / 3 * kPi * 24);
  const auto sh = exact_brep(shear(box(2, 2, 2), 0.5, 0, 0, 0, 0, 0));
  expect_volume(sh.volume, 8);
  expect_box(sh.bbox, Vec3(-1.5, -1, -1), Vec3(1.5, 1, 1));
  // Uniform scale and a mirror stay analytic.
  const auto m = exact_brep(scale(translate(cylinder(1, 2), 3, 0, 0), Vec3(-2, 2, 2)));
  EXPECT_TRUE(m.valid);
  expect_volume(m.volume, kPi * 4 * 4);
  expect_box(m.bbox, Vec3(-8, -2, 0), Vec3(-4, 2, 4));
}

TEST(ToBrep, SharpBooleans) {
  // A plate with a through hole.
  const auto cut = exact_brep(subtract(box(10, 10, 2), translate(cylinder(2, 4), 0, 0, -2)));
  expect_volume(cut.volume, 200 - kPi * 4 * 2);
  EXPECT_TRUE(cut.valid);
  // A lens: two unit spheres one radius apart; each cap has height 1/2.
  const auto lens = exact_brep(intersect(sphere(1), translate(sphere(1), 1, 0, 0)));
  const double h = 0.5;
  expect_volume(lens.volume, 2 * kPi * h * h * (3 - h) / 3);
  // Overlapping union.
  const auto u = exact_brep(unite(box(2, 2, 2), translate(box(2, 2, 2), 1, 0, 0)));
  expect_volume(u.volume, 12);
  EXPECT_EQ(u.solids, 1u);
}

TEST(ToBrep, HalfSpaceIsClippedToTheBody) {
  const auto r = exact_brep(intersect(sphere(5), half_space(Vec3(0, 0, 1), 1)));
  const double h = 4;  // the cap above z = 1 is cut away
  expect_volume(r.volume, 4.0 / 3 * kPi * 125 - kPi * h * h * (15 - h) / 3);
  expect_box(r.bbox, Vec3(-5, -5, -5), Vec3(5, 5, 1));
}

TEST(ToBrep, ArraysCopyTheChild) {
  const auto p = exact_brep(polar_array(translate(sphere(1), 5, 0, 0), 6));
  EXPECT_EQ(p.solids, 6u);
  expect_volume(p.volume, 6 * 4.0 / 3 * kPi);
  expect_box(p.bbox, Vec3(-6, -5 * std::sqrt(3.0) / 2 - 1, -1),
             Vec3(6, 5 * std::sqrt(3.0) / 2 + 1, 1));
  const auto l = exact_brep(linear_array(box(1, 1, 1), 4, Vec3(2, 0, 0)));
  EXPECT_EQ(l.solids, 4u);
  expect_volume(l.volume, 4);
  expect_box(l.bbox, Vec3(-0.5, -0.5, -0.5), Vec3(6.5, 0.5, 0.5));
}

TEST(ToBrep, QuadricsSampleIsExact) {
  const Shape q = parts::find_sample("quadrics")->build();
  EXPECT_FALSE(first_non_exact(q).has_value());
  const auto r = exact_brep(q);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 5u);  // the double cone is two solids meeting at its apex
  const double t = std::tan(30 * kPi / 180) * 4;
  const double want = 4.0 / 3 * kPi * (5 * 3 * 2 + 64) + 2 * kPi * t * t * 4 / 3 + kPi * 9 * 8;
  expect_volume(r.volume, want);
  expect_box(r.bbox, Vec3(-26, -4, -4), Vec3(17, 4, 4), 0.05);
}

TEST(ToBrep, HelicalSweepIsAScrewMotionOfTheProfile) {
  const double wire = 0.8, mean = 6, pitch = 3, turns = 6;
  const Shape spring = helical_sweep(translate(sphere(wire), mean, 0, 0), pitch, turns);
  const auto r = exact_brep(spring);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 1u);
  // Screw motion of a meridian disc: V = turns * 2π * x̄ * area.
  expect_volume(r.volume, turns * 2 * kPi * mean * kPi * wire * wire);
  EXPECT_NEAR(r.bbox.lo.z(), -wire, 0.02);
  EXPECT_NEAR(r.bbox.hi.z(), pitch * turns + wire, 0.02);
  EXPECT_NEAR(r.bbox.hi.x(), mean + wire, 0.02);
  EXPECT_EQ(r.face_types.count("plane"), 1u);  // the two end discs
}

TEST(ToBrep, ThreadOnACoreIsOneSolidOfTheSweptVolume) {
  // A square ridge x in [3, 5], |z| <= 0.6, four turns of pitch 2, on a core of radius 4 that
  // spans the helix: the core plus, per turn, 2π ∫ x dA over the ridge's part outside it.
  const double pitch = 2, turns = 4, rc = 4;
  const Shape ridge = translate(box(2, 1, 1.2), 4, 0, 0);
  const Shape core = translate(cylinder(rc, 14), 0, 0, -3);
  const double want = kPi * rc * rc * 14 + turns * 2 * kPi * 1.2 * (25 - 16) / 2;
  const Shape right = helical_sweep(ridge, pitch, turns);
  for (const Shape& helix : {right, scale(right, Vec3(1, -1, 1)),
                             translate(rotate(right, Vec3::UnitZ(), 45), 0, 0, 0.25)}) {
    const auto r = exact_brep(unite(core, helix));
    EXPECT_TRUE(r.valid);
    EXPECT_EQ(r.solids, 1u);
    expect_volume(r.volume, want);
    // Built, not fused: the cylinder below the first turn and above the last, in halves.
    EXPECT_EQ(r.face_types.at("cylinder"), 4u);
    EXPECT_EQ(r.face_types.at("plane"), 4u);  // the core's ends and the ridge's end caps
  }
}

TEST(ToBrep, ThreadEndsAreBooleansOfTheirEndTurns) {
  // The thread on a core of ThreadOnACoreIsOneSolidOfTheSweptVolume with a collar over its first
  // turn (a screw's head) and a 45° cone over its last (the end chamfer): built with booleans of
  // the end turns alone, it is the solid the booleans of the whole threaded core make (the same
  // set written so that the shortcut does not apply: the cone first, the union nested).
  const double pitch = 2, turns = 4;
  const Shape ridge = translate(box(2, 1, 1.2), 4, 0, 0);
  const Shape core = translate(cylinder(4, 14), 0, 0, -3);
  const Shape head = translate(cylinder(7, 3.5), 0, 0, -3);
  const Shape tip = translate(cone(16, 2, 14), 0, 0, -4);
  const Shape right = helical_sweep(ridge, pitch, turns);
  for (const Shape& helix : {right, scale(right, Vec3(1, -1, 1))}) {
    const auto fast = exact_brep(intersect(unite({core, helix, head}), tip));
    const auto whole = exact_brep(intersect(tip, unite(unite(core, helix), head)));
    for (const auto* r : {&fast, &whole}) {
      EXPECT_TRUE(r->valid);
      EXPECT_EQ(r->solids, 1u);
    }
    EXPECT_NEAR(fast.volume, whole.volume, 1e-6 * whole.volume);
    EXPECT_EQ(fast.face_types, whole.face_types);
    expect_box(fast.bbox, whole.bbox.lo, whole.bbox.hi, 1e-6);
  }
}

// The same over seeded random threads (pitch, ridge, core, turns, hand, where the collar and the
// cone reach): the thread's pieces are oriented by their lowest plane, not by OCCT's
// classification, so a solid turned inside out would show here as a negative or wrong volume.
TEST(ToBrep, ThreadEndsAreBooleansOfTheirEndTurnsOverRandomThreads) {
  std::mt19937 rng(20);
  const auto uniform = [&rng](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  for (int trial = 0; trial < 4; ++trial) {
    const double pitch = uniform(1, 2.5), rc = uniform(3, 6), turns = double(3 + trial % 3);
    const double height = uniform(0.45, 0.65) * pitch, depth = uniform(0.8, 1.5);
    const bool left = trial % 2 == 1;
    SCOPED_TRACE("pitch " + std::to_string(pitch) + " rc " + std::to_string(rc) + " turns " +
                 std::to_string(turns) + (left ? " left" : " right"));
    const Shape ridge = translate(box(depth + 1, 1, height), rc + depth / 2 - 0.5, 0, 0);
    const double z0 = -1.5 * pitch, z1 = (turns + 1.5) * pitch;
    const Shape core = translate(cylinder(rc, z1 - z0), 0, 0, z0);
    const Shape head = translate(cylinder(rc + depth + 2, uniform(1.2, 1.8) * pitch), 0, 0, z0);
    const double top = z1 - uniform(0.6, 1.2) * pitch, r_tip = rc - 0.2;
    const Shape tip = translate(cone(r_tip + top - z0 + 1, r_tip, top - z0 + 1), 0, 0, z0 - 1);
    const Shape right = helical_sweep(ridge, pitch, turns);
    const Shape helix = left ? scale(right, Vec3(1, -1, 1)) : right;
    const auto fast = exact_brep(intersect(unite({core, helix, head}), tip));
    const auto whole = exact_brep(intersect(tip, unite(unite(core, helix), head)));
    for (const auto* r : {&fast, &whole}) {
      EXPECT_TRUE(r->valid);
      EXPECT_EQ(r->solids, 1u);
      EXPECT_GT(r->volume, 0);
    }
    EXPECT_NEAR(fast.volume, whole.volume, 1e-6 * whole.volume);
    EXPECT_EQ(fast.face_types, whole.face_types);
    expect_box(fast.bbox, whole.bbox.lo, whole.bbox.hi, 1e-6);
  }
}

TEST(ToBrep, BallBearingHasToroidalAndSphericalFacesAndNoTriangles) {
  const Shape b = parts::find_sample("ball_bearing")->build();
  BrepOptions o;
  o.mode = BrepMode::Exact;
  const auto bodies = to_brep({Body{"bearing", b, std::nullopt, ""}}, o);
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_TRUE(bodies[0].exact);
  EXPECT_EQ(bodies[0].triangles, 0u);
  const auto r = test::read_brep(bodies[0].brep);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 17u);  // two races and 15 balls
  EXPECT_EQ(r.face_types.at("sphere"), 15u);
  EXPECT_GE(r.face_types.at("torus"), 2u);
  EXPECT_LE(r.face_types.at("plane"), 8u);  // the races' annular sides only
  // Analytic: rings minus the groove's circular segments (Pappus), plus the balls.
  const double pitch_r = 16.75, g = 3.2, d = 2, w = 14;
  const double c = std::sqrt(g * g - d * d);
  const double seg = g * g * std::acos(d / g) - d * c;  // segment area beyond distance d
  const double ybar = 2 * c * c * c / (3 * seg);        // its centroid from the circle centre
  const double outer = kPi * (23.5 * 23.5 - 18.75 * 18.75) * w - 2 * kPi * (pitch_r + ybar) * seg;
  const double inner = kPi * (14.75 * 14.75 - 10 * 10) * w - 2 * kPi * (pitch_r - ybar) * seg;
  const double balls = 15 * 4.0 / 3 * kPi * 27;
  expect_volume(r.volume, outer + inner + balls);
  expect_volume(bodies[0].volume, outer + inner + balls);
}

TEST(ToBrep, SpurGearHasInvoluteSplinesAndCircularArcs) {
  GearProfile g;
  g.module = 2;
  g.teeth = 17;
  const double t = 8;
  const auto r = exact_brep(involute_gear(g, t));
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 1u);
  // The prism of the section, its area from the simulated rack cut (util/gear_area.hpp), not
  // from the outline the writer draws its splines through.
  const double area = test::generated_gear_area(g);
  expect_volume(r.volume, area * t);
  EXPECT_NEAR(r.volume, area * t, 5e-4 * area * t);
  const GearDimensions d = gear_dimensions(g);
  EXPECT_NEAR(r.bbox.hi.x(), d.tip_radius, 1e-4);  // tooth 0 on +x, cut by the tip circle
  EXPECT_NEAR(r.bbox.lo.z(), 0, 1e-6);
  EXPECT_NEAR(r.bbox.hi.z(), t, 1e-6);
  EXPECT_GE(r.face_types.at("plane"), 2u);  // the ends, and radial flanks below the base circle
  EXPECT_EQ(r.face_types.at("cylinder"), 2u * 17);       // tip and root lands
  EXPECT_GE(r.face_types.at("extrusion"), 2u * 2 * 17);  // B-spline flanks and fillets, extruded
}

TEST(ToBrep, HelicalGearsKeepTheSectionArea) {
  GearProfile g;
  g.module = 1.5;
  g.teeth = 14;
  const double t = 10, area = test::generated_gear_area(g);
  const auto h = exact_brep(involute_gear(g, t, 20));
  EXPECT_TRUE(h.valid);
  expect_volume(h.volume, area * t);  // a twisted prism has the volume of a straight one
  EXPECT_NEAR(h.bbox.hi.z(), t, 1e-4);
  const auto hb = exact_brep(involute_gear(g, t, 20, true));
  EXPECT_TRUE(hb.valid);
  EXPECT_EQ(hb.solids, 1u);
  expect_volume(hb.volume, area * t);
}

// A bevel gear's faces are cones through its apex between the heel's back cone and the toe's:
// sewn, they hold the field's volume (its fine mesh, extrapolated from two cells) and lie on
// its surface, for either flank.
TEST(ToBrep, BevelGearIsSewnFromItsCones) {
  for (const BevelFlank flank : {BevelFlank::SphericalInvolute, BevelFlank::Tredgold}) {
    SCOPED_TRACE(int(flank));
    const BevelGear g{
        .module = 1.5, .teeth = 14, .pitch_angle = 35, .face_width = 4, .flank = flank};
    const Shape s = bevel_gear(g);
    const auto r = exact_brep(s);
    EXPECT_TRUE(r.valid);
    EXPECT_EQ(r.solids, 1u);
    EXPECT_EQ(r.closed_shells, 1u);
    // Per tooth: heel, toe, two fillets, two flanks, tip and root; the back and the toe disc.
    std::size_t faces = 0;
    for (const auto& [type, n] : r.face_types) faces += n;
    EXPECT_EQ(faces, 8u * 14 + 2);
    mesh::MeshOptions o;
    o.threads = 2;
    o.resolution = 0.12;
    const double coarse = mesh::mass_properties(mesh::mesh_shape(s, o)).volume;
    o.resolution = 0.06;
    const double fine = mesh::mass_properties(mesh::mesh_shape(s, o)).volume;
    EXPECT_NEAR(r.volume, fine + (fine - coarse) / 3, 2e-4 * fine) << coarse << " " << fine;
    const BevelGearDimensions d = bevel_gear_dimensions(g);
    EXPECT_NEAR(r.bbox.lo.z(), 0, 1e-6);
    EXPECT_NEAR(r.bbox.hi.x(), d.tip_radius, 1e-3);  // tooth 0 on +x, its heel tip circle
    const Box3 world = Box3::from_corners(Vec3(-20, -20, -1), Vec3(20, 20, 20));
    EXPECT_LT(step::surface_deviation(step::lower_exact(s, world, {}), s, 0.01), 1e-3);
  }
}

// A throated worm wheel is one tooth cut by the torus, turned round and sewn: the same solid as
// OCCT's boolean of the whole gear with the torus (the general construction), for a torus that
// stays off the end faces (the defaults, a large count) and one that reaches them (a narrow face
// width), fillets that meet (no root arc), no bore, a steep lead.
TEST(ToBrep, ThroatedGearIsOneToothCutAndTurnedRound) {
  const std::vector<parts::Values> cases = {
      {},
      {{"face_width", 3}},                              // the torus cuts both end faces
      {{"face_width", 3}, {"bore", 0}, {"starts", 4}},  // ... with no bore, a steep lead
      {{"teeth", 10}, {"pressure_angle", 30}},          // fillets that meet
      {{"teeth", 60}, {"diameter_quotient", 20}},       // a larger count
  };
  for (const parts::Values& v : cases) {
    std::string name;
    for (const auto& [k, x] : v) name += k + "=" + std::to_string(x) + " ";
    SCOPED_TRACE(name);
    const Shape s = parts::build(*parts::find_part("worm_wheel"), v).at(0).shape;
    const TopoDS_Shape built = step::lower_throated_gear(s);
    ASSERT_FALSE(built.IsNull());
    EXPECT_TRUE(BRepCheck_Analyzer(built).IsValid());
    std::size_t solids = 0;
    for (TopExp_Explorer e(built, TopAbs_SOLID); e.More(); e.Next()) ++solids;
    EXPECT_EQ(solids, 1u);
    const Box3 world = field::bounds(s);
    EXPECT_LT(step::surface_deviation(built, s, 0.01), 0.01);
    // The general construction: the gear (less its bore) cut by the torus.
    ASSERT_EQ(s.kind(), NodeKind::Difference);
    const TopoDS_Shape whole = BRepAlgoAPI_Cut(step::lower_exact(s.child(0), world, {}),
                                               step::lower_exact(s.child(1), world, {}))
                                   .Shape();
    GProp_GProps a, b;
    BRepGProp::VolumeProperties(built, a, 1e-7);
    BRepGProp::VolumeProperties(whole, b, 1e-7);
    EXPECT_NEAR(a.Mass(), b.Mass(), 1e-6 * b.Mass());
    EXPECT_NEAR(a.CentreOfMass().Distance(b.CentreOfMass()), 0, 1e-6);
  }
  // Through exact mode's writer path: the same solid.
  const Shape s = parts::build(*parts::find_part("worm_wheel"), {{"face_width", 3}}).at(0).shape;
  const auto r = exact_brep(s);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 1u);
  EXPECT_EQ(r.closed_shells, 1u);
}

// A bevel gear's bore is a hole in its two discs and a cylinder between them, sewn with the
// rest: the solid OCCT's boolean cut of the bore gives.
TEST(ToBrep, BevelGearBoreIsSewnIn) {
  for (const auto& [part, body] : {std::pair{"bevel_gear", 0}, std::pair{"bevel_gear_pair", 1}}) {
    SCOPED_TRACE(part);
    Shape s = parts::build(*parts::find_part(part), {}).at(body).shape;
    while (s.kind() == NodeKind::Translate || s.kind() == NodeKind::Rotate) s = s.child(0);
    ASSERT_EQ(s.kind(), NodeKind::Difference);
    const TopoDS_Shape built = step::lower_bored_bevel_gear(s);
    ASSERT_FALSE(built.IsNull());
    EXPECT_TRUE(BRepCheck_Analyzer(built).IsValid());
    const Box3 world = field::bounds(s);
    const TopoDS_Shape cut = BRepAlgoAPI_Cut(step::lower_exact(s.child(0), world, {}),
                                             step::lower_exact(s.child(1), world, {}))
                                 .Shape();
    GProp_GProps a, b;
    BRepGProp::VolumeProperties(built, a, 1e-7);
    BRepGProp::VolumeProperties(cut, b, 1e-7);
    EXPECT_NEAR(a.Mass(), b.Mass(), 1e-6 * b.Mass());
    EXPECT_NEAR(a.CentreOfMass().Distance(b.CentreOfMass()), 0, 1e-6);
    std::size_t faces = 0, cut_faces = 0;
    for (TopExp_Explorer e(built, TopAbs_FACE); e.More(); e.Next()) ++faces;
    for (TopExp_Explorer e(cut, TopAbs_FACE); e.More(); e.Next()) ++cut_faces;
    EXPECT_EQ(faces, cut_faces);
    EXPECT_LT(step::surface_deviation(built, s, 0.01), 0.01);
  }
}

TEST(ToBrep, RackIsAPrismOfItsOutline) {
  RackProfile p;
  p.module = 2;
  p.teeth = 6;
  const auto r = exact_brep(rack(p, 5));
  EXPECT_TRUE(r.valid);
  expect_volume(r.volume, polygon_area(rack_outline(p, 64)) * 5);
  const RackDimensions d = rack_dimensions(p);
  expect_box(r.bbox, Vec3(0, 0, 0), Vec3(d.length, d.tip_line, 5), 1e-4);
}

TEST(ToBrep, MeshModeIsWithinTheMeshError) {
  BrepOptions o;
  o.mode = BrepMode::Mesh;
  const auto bodies = to_brep({Body{"ball", sphere(5), std::nullopt, ""}}, o);
  ASSERT_EQ(bodies.size(), 1u);
  const BrepBody& b = bodies[0];
  EXPECT_FALSE(b.exact);
  EXPECT_EQ(b.mesh_reason, "mesh mode");
  EXPECT_GT(b.triangles, 100u);
  EXPECT_LE(b.triangles, o.face_budget);
  EXPECT_GT(b.mesh_error, 0);
  EXPECT_LT(b.mesh_error, 0.1);
  const auto r = test::read_brep(b.brep);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 1u);
  EXPECT_EQ(r.face_types.size(), 1u);  // planes only
  const double area = 4 * kPi * 25;
  EXPECT_NEAR(r.volume, 4.0 / 3 * kPi * 125, area * b.mesh_error);
  // The writer measures a solid of planes by the fixed Gauss rule, exact on polygons: it agrees
  // with the reader's adaptive integration to its 1e-6.
  EXPECT_NEAR(b.volume, r.volume, 1e-6 * r.volume);
}

// The area a body reports (FreeCAD's Area, the STEP validation property): a cylinder r = 3,
// h = 10 with a 2 x 2 square hole along its axis, 2 pi r h + 4 x 2 h + 2 (pi r^2 - 4).
TEST(ToBrep, ReportsTheAreaOfItsFaces) {
  const auto b = to_brep({Body{"tube", subtract(cylinder(3, 10), box(2, 2, 30)), std::nullopt, ""}},
                         BrepOptions{});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].exact);
  EXPECT_NEAR(b[0].area, 2 * kPi * 3 * 10 + 8 * 10 + 2 * (kPi * 9 - 4), 1e-6 * b[0].area);
}

TEST(ToBrep, MeshedBoxMergesCoplanarTriangles) {
  BrepOptions o;
  o.mode = BrepMode::Mesh;
  o.mesh_resolution = 0.5;
  const auto b = to_brep({Body{"box", box(4, 6, 8), std::nullopt, ""}}, o);
  const auto r = test::read_brep(b[0].brep);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.face_types.size(), 1u);
  // The six sides come out as a few large faces (corners may keep a small chamfer).
  EXPECT_LT(r.face_types.at("plane"), 40u);
  EXPECT_LT(r.face_types.at("plane"), b[0].triangles);
  EXPECT_NEAR(r.volume, 192, 208 * b[0].mesh_error + 0.1);
}

TEST(ToBrep, AutoMeshesOnlyTheNonExactOperand) {
  using namespace frep::model::vars;
  // A plate minus a formula ball: the plate stays analytic, the ball is meshed.
  const Shape ball = implicit(sqrt(x * x + y * y + z * z) - 3);
  const Shape s = subtract(box(20, 20, 4), translate(ball, 0, 0, 2));
  std::vector<std::string> notes;
  BrepOptions o;
  o.note = [&](const std::string& n) { notes.push_back(n); };
  const auto bodies = to_brep({Body{"plate", s, std::nullopt, ""}}, o);
  const BrepBody& b = bodies[0];
  EXPECT_FALSE(b.exact);
  EXPECT_EQ(b.mesh_reason, "implicit");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("'plate' is mesh-based (implicit)"), std::string::npos) << notes[0];
  const auto r = test::read_brep(b.brep);
  EXPECT_TRUE(r.valid);
  // The ball's lower half (radius 3, centre on the top face) is taken out of the plate.
  const double want = 1600 - 2.0 / 3 * kPi * 27;
  EXPECT_NEAR(r.volume, want, 2 * kPi * 9 * b.mesh_error + 1e-6 * want);
  EXPECT_EQ(r.face_types.size(), 1u);
  EXPECT_LE(r.face_types.at("plane"), b.triangles + 6);
  expect_box(r.bbox, Vec3(-10, -10, -2), Vec3(10, 10, 2));
}

TEST(ToBrep, RoundAtRightAnglesIsARollingBallFillet) {
  // The rivet of fig. 7: shank and head meet at right angles, rounded with r = 0.5.
  const Shape rivet = parts::find_sample("rivet")->build();
  EXPECT_FALSE(first_non_exact(rivet).has_value());
  const auto r = exact_brep(rivet);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.face_types.at("torus"), 1u);
  // Shank + frustum + the fillet's ring: a square corner r x r less a quarter disc, its
  // centroid r (10 - 3π) / (12 - 3π) off the shank (Pappus).
  const double fr = 0.5, area = fr * fr * (1 - kPi / 4);
  const double rho = 2 + fr * (10 - 3 * kPi) / (12 - 3 * kPi);
  expect_volume(r.volume, kPi * 4 * 12 + kPi * (16 + 8 + 4) + 2 * kPi * rho * area);
  expect_box(r.bbox, Vec3(-4, -4, 0), Vec3(4, 4, 15));
}

TEST(ToBrep, RoundAtOtherAnglesIsMeshedInAuto) {
  // A sphere on a box: the seam is not a right angle, so the field's round is no fillet.
  const Shape s = round_union(box(10, 10, 2), translate(sphere(2), 0, 0, 2), 0.5);
  BrepOptions o;
  o.mesh_resolution = 0.4;
  o.mode = BrepMode::Exact;
  EXPECT_THROW(brep_string(s, o), Error);
  o.mode = BrepMode::Auto;
  const auto b = to_brep({Body{"knob", s, std::nullopt, ""}}, o);
  EXPECT_FALSE(b[0].exact);
  EXPECT_EQ(b[0].mesh_reason, "round_union");
  EXPECT_TRUE(test::read_brep(b[0].brep).valid);
}

TEST(ToBrep, RFunctionBooleansLowerExactly) {
  // The same solid as the sharp union: a 4 mm cube and a ball of r 1.5 centred on its +x face,
  // inside the face's square, so half the ball is added: 64 + (2/3) pi 1.5^3 mm^3.
  const Shape s = r_unite({box(4, 4, 4), translate(sphere(1.5), 2, 0, 0)});
  const auto b = to_brep({Body{"r", s, std::nullopt, ""}});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].exact) << b[0].mesh_reason;
  EXPECT_NEAR(b[0].volume, 64 + 2.0 / 3.0 * std::numbers::pi * 1.5 * 1.5 * 1.5, 1e-6);
  EXPECT_FALSE(first_non_exact(s).has_value());
}

TEST(ToBrep, ExactModeNamesTheKindItCannotLower) {
  const Shape handle = parts::find_sample("handle")->build();
  EXPECT_EQ(first_non_exact(handle), "implicit");
  BrepOptions o;
  o.mode = BrepMode::Exact;
  try {
    to_brep({Body{"handle", handle, std::nullopt, ""}}, o);
    FAIL() << "exact mode lowered a formula";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    const std::string m = e.what();
    EXPECT_NE(m.find("'handle'"), std::string::npos) << m;
    EXPECT_NE(m.find("'implicit'"), std::string::npos) << m;
    EXPECT_NE(m.find("--step-mode"), std::string::npos) << m;
    EXPECT_NE(m.find("(at "), std::string::npos) << m;  // the path to the node
  }
}

// A budget the default decimation bound misses is met by a coarser bound, not by a refusal:
// the body stays one closed solid within 16 x that default (1/1000 of its side), its volume
// the sphere's within area x the bound it reports.
TEST(ToBrep, MeetsTheFaceBudgetByACoarserMesh) {
  BrepOptions o;
  o.mode = BrepMode::Mesh;
  const BrepBody fine = to_brep({Body{"ball", sphere(5), std::nullopt, ""}}, o)[0];
  o.face_budget = fine.triangles / 3;
  const BrepBody b = to_brep({Body{"ball", sphere(5), std::nullopt, ""}}, o)[0];
  EXPECT_LE(b.triangles, o.face_budget);
  EXPECT_GT(b.mesh_error, fine.mesh_error);
  EXPECT_LE(b.mesh_error, 16 * 10.0 / 1000);
  const auto r = test::read_brep(b.brep);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.solids, 1u);
  EXPECT_NEAR(r.volume, 4.0 / 3 * kPi * 125, 4 * kPi * 25 * b.mesh_error);
}

TEST(ToBrep, RefusesAMeshOverTheFaceBudget) {
  const Shape handle = parts::find_sample("handle")->build();
  BrepOptions o;
  o.face_budget = 50;
  try {
    to_brep({Body{"handle", handle, std::nullopt, ""}}, o);
    FAIL() << "50 faces cannot hold the handle";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_EQ(e.where(), "face_budget");
    const std::string m = e.what();
    EXPECT_NE(m.find("face budget of 50"), std::string::npos) << m;
    EXPECT_NE(m.find("--face-budget"), std::string::npos) << m;
    EXPECT_NE(m.find("'handle'"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

// The exact BRep of a model lies on the model's surface (within the triangulation's deflection);
// a solid of another shape (OCCT's booleans can return one, valid, when they miss an
// intersection) is found off it by about how far its faces are.
TEST(SurfaceDeviation, FindsASolidOfAnotherShape) {
  const model::Shape tube = model::subtract(
      {model::cylinder(3, 10), model::translate(model::cylinder(1.5, 12), 0, 0, -1)});
  const Box3 world = Box3::from_corners(Vec3(-5, -5, -2), Vec3(5, 5, 12));
  const double deflection = 0.01;
  const TopoDS_Shape right = step::lower_exact(tube, world, {});
  EXPECT_LT(step::surface_deviation(right, tube, deflection), 3 * deflection);
  // The tube with a bore of 1.2 (0.3 mm off), and without its bore (1.5 mm at the axis).
  const model::Shape narrower = model::subtract(
      {model::cylinder(3, 10), model::translate(model::cylinder(1.2, 12), 0, 0, -1)});
  Vec3 at = Vec3::Zero();
  const double off =
      step::surface_deviation(step::lower_exact(narrower, world, {}), tube, deflection, &at);
  EXPECT_NEAR(off, 0.3, 0.02);
  EXPECT_NEAR(std::hypot(at.x(), at.y()), 1.2, 0.02);
  EXPECT_GT(
      step::surface_deviation(step::lower_exact(model::cylinder(3, 10), world, {}), tube, 0.05),
      0.5);
}

// The samples follow the faces' areas but every face gets some: a hole of 0.2 mm radius in a
// plate of 100 mm (a thousandth of its area) that should have been 0.3 mm is found 0.1 mm off.
TEST(SurfaceDeviation, FindsASmallFaceOffTheModel) {
  const auto plate = [](double hole) {
    return model::subtract(
        {model::box(100, 100, 2), model::translate(model::cylinder(hole, 4), 20, 20, -2)});
  };
  const Box3 world = Box3::from_corners(Vec3(-51, -51, -2), Vec3(51, 51, 2));
  const double deflection = 0.005;
  EXPECT_LT(
      step::surface_deviation(step::lower_exact(plate(0.3), world, {}), plate(0.3), deflection),
      3 * deflection);
  Vec3 at = Vec3::Zero();
  const double off = step::surface_deviation(step::lower_exact(plate(0.2), world, {}), plate(0.3),
                                             deflection, &at);
  EXPECT_NEAR(off, 0.1, 0.01);
  EXPECT_NEAR(std::hypot(at.x() - 20, at.y() - 20), 0.2, 0.01);
}

TEST(BrepMode, ParsesTheThreeSpellings) {
  EXPECT_EQ(parse_brep_mode("exact"), BrepMode::Exact);
  EXPECT_EQ(parse_brep_mode("MESH"), BrepMode::Mesh);
  EXPECT_EQ(parse_brep_mode("auto"), BrepMode::Auto);
  try {
    parse_brep_mode("exactly");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("valid: exact, mesh, auto"), std::string::npos);
  }
}

}  // namespace
}  // namespace frep::exchange
