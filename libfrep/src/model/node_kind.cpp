// SPDX-License-Identifier: MIT
// The node kind table: every kind's parameters (unit, default, range, doc) and what the
// exporters build natively.
#include "frep/model/node_kind.hpp"

#include <cmath>
#include <stdexcept>

#include "frep/error.hpp"
#include "frep/model/gear_bevel.hpp"
#include "frep/model/gear_geometry.hpp"

namespace frep::model {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Parameter makers, named for the range they give; `d` is the default (kRequired: none).
constexpr ParamInfo finite_mm(std::string_view n, std::string_view doc, double d = kRequired) {
  return {n, "mm", doc, d};
}
constexpr ParamInfo positive_mm(std::string_view n, std::string_view doc, double d = kRequired) {
  return {n, "mm", doc, d, 0, kInf, true, true};
}
constexpr ParamInfo nonnegative_mm(std::string_view n, std::string_view doc, double d = kRequired) {
  return {n, "mm", doc, d, 0, kInf, false, true};
}
constexpr ParamInfo finite(std::string_view n, std::string_view doc, double d = kRequired) {
  return {n, "", doc, d};
}
constexpr ParamInfo degrees(std::string_view n, std::string_view doc, double d = kRequired) {
  return {n, "deg", doc, d};
}
constexpr ParamInfo ranged(std::string_view n, std::string_view unit, std::string_view doc,
                           double d, double lo, double hi, bool lo_open = false,
                           bool hi_open = false) {
  return {n, unit, doc, d, lo, hi, lo_open, hi_open};
}
constexpr ParamInfo count(std::string_view n, std::string_view doc, double d, double lo,
                          double hi) {
  return {n, "", doc, d, lo, hi, false, false, ParamType::Count};
}
constexpr ParamInfo flag(std::string_view n, std::string_view doc, double d = 0) {
  return {n, "", doc, d, 0, 1, false, false, ParamType::Flag};
}

using P = ParamInfo;
constexpr P kSphere[] = {positive_mm("r", "radius")};
constexpr P kEllipsoid[] = {positive_mm("a", "semi-axis along x"),
                            positive_mm("b", "semi-axis along y"),
                            positive_mm("c", "semi-axis along z")};
constexpr P kBox[] = {positive_mm("x", "size along x"), positive_mm("y", "size along y"),
                      positive_mm("z", "size along z")};
constexpr P kCylinder[] = {positive_mm("r", "radius"), positive_mm("h", "height, from z = 0")};
constexpr P kCone[] = {nonnegative_mm("r1", "radius at z = 0"),
                       nonnegative_mm("r2", "radius at z = h (0: a pointed cone)", 0),
                       positive_mm("h", "height")};
constexpr P kTorus[] = {positive_mm("R", "major radius"), positive_mm("r", "tube radius, below R")};
constexpr P kHalfSpace[] = {finite("nx", "outward normal, x"), finite("ny", "outward normal, y"),
                            finite("nz", "outward normal, z"),
                            finite_mm("d", "offset along the unit normal", 0)};
constexpr P kQuadric[] = {finite("A", "x^2", 0),     finite("B", "y^2", 0), finite("C", "z^2", 0),
                          finite("D", "2xy", 0),     finite("E", "2xz", 0), finite("F", "2yz", 0),
                          finite("G", "2x", 0),      finite("H", "2y", 0),  finite("J", "2z", 0),
                          finite("K", "constant", 0)};
constexpr P kExplicit[] = {finite_mm("x0", "domain start in x"), finite_mm("x1", "domain end in x"),
                           finite_mm("y0", "domain start in y"), finite_mm("y1", "domain end in y"),
                           finite_mm("base", "the solid's floor z", 0)};
#define FREP_DOMAIN                                                                           \
  finite("u0", "parameter domain start in u"), finite("u1", "parameter domain end in u"),     \
      finite("v0", "parameter domain start in v"), finite("v1", "parameter domain end in v"), \
      flag("periodic_u", "the u sides are one seam"),                                         \
      flag("periodic_v", "the v sides are one seam"),                                         \
      flag("pole_u0", "the side u = u0 is one point"),                                        \
      flag("pole_u1", "the side u = u1 is one point"),                                        \
      flag("pole_v0", "the side v = v0 is one point"),                                        \
      flag("pole_v1", "the side v = v1 is one point"),                                        \
      nonnegative_mm("thickness", "shell thickness about an open surface (0: closed)", 0)
constexpr P kParametric[] = {FREP_DOMAIN};
constexpr P kParEllipsoid[] = {FREP_DOMAIN, positive_mm("r1", "radius along x"),
                               positive_mm("r2", "radius along y"),
                               positive_mm("r3", "radius along z")};
constexpr P kParCylinder[] = {FREP_DOMAIN, positive_mm("r1", "radius along x"),
                              positive_mm("r2", "radius along y"),
                              positive_mm("r3", "height per radian of v")};
constexpr P kParCone[] = {FREP_DOMAIN, positive_mm("r1", "base radius along x"),
                          positive_mm("r2", "base radius along y"),
                          positive_mm("r3", "height scale"),
                          ranged("k", "", "apex parameter", kRequired, 0, kInf, true, true)};
constexpr P kParTorus[] = {FREP_DOMAIN, positive_mm("R", "major radius"),
                           positive_mm("r", "tube radius, below R")};
constexpr P kParSeashell[] = {FREP_DOMAIN,
                              ranged("k", "", "growth of eq. 10", kRequired, 0, kInf, true, true)};
#undef FREP_DOMAIN
constexpr P kSuperElliptic[] = {positive_mm("d1", "reach of the blend into the first shape"),
                                positive_mm("d2", "reach into the second shape (default d1)"),
                                ranged("t", "", "exponent (2: elliptic)", 2, 1, kInf, false, true)};
constexpr P kDisplacement[] = {finite_mm("a0", "amount of the bump (> 0 adds material)"),
                               positive_mm("a1", "reach into the first shape"),
                               positive_mm("a2", "reach into the second shape (default a1)")};
constexpr P kRound[] = {positive_mm("r", "fillet radius")};
constexpr P kTranslate[] = {finite_mm("x", "offset in x", 0), finite_mm("y", "offset in y", 0),
                            finite_mm("z", "offset in z", 0)};
constexpr P kRotate[] = {finite("ax", "axis, x", 0), finite("ay", "axis, y", 0),
                         finite("az", "axis, z", 1),
                         degrees("angle", "turn about the axis, right-handed")};
constexpr P kScale[] = {finite("sx", "factor in x (non-zero; < 0 mirrors)"),
                        finite("sy", "factor in y (default sx)"),
                        finite("sz", "factor in z (default sx)")};
constexpr P kShear[] = {finite("xy", "x += xy * y", 0), finite("xz", "x += xz * z", 0),
                        finite("yx", "y += yx * x", 0), finite("yz", "y += yz * z", 0),
                        finite("zx", "z += zx * x", 0), finite("zy", "z += zy * y", 0)};
constexpr P kAffine[] = {finite("m00", "row 0", 1), finite("m01", "row 0", 0),
                         finite("m02", "row 0", 0), finite_mm("m03", "row 0 (offset)", 0),
                         finite("m10", "row 1", 0), finite("m11", "row 1", 1),
                         finite("m12", "row 1", 0), finite_mm("m13", "row 1 (offset)", 0),
                         finite("m20", "row 2", 0), finite("m21", "row 2", 0),
                         finite("m22", "row 2", 1), finite_mm("m23", "row 2 (offset)", 0)};
constexpr P kPolar[] = {
    count("n", "copies", kRequired, 1, 100000),
    ranged("angle", "deg", "spread of the copies (360: evenly round)", 360, 0, 360, true, false)};
constexpr P kLinear[] = {count("n", "copies", kRequired, 1, 100000),
                         finite_mm("dx", "step in x", 0), finite_mm("dy", "step in y", 0),
                         finite_mm("dz", "step in z", 0)};
constexpr P kOffset[] = {finite_mm("d", "growth (< 0 shrinks)")};
constexpr P kShell[] = {positive_mm("t", "wall thickness, inside the surface")};
constexpr P kHelix[] = {positive_mm("pitch", "rise per turn"),
                        ranged("turns", "", "number of turns", kRequired, 0, 10000, true, false)};

// Gear defaults are the profile structs' (stated once, in gear_geometry.hpp).
constexpr GearProfile kG{};
constexpr RackProfile kR{};
constexpr P kGear[] = {
    ranged("module", "mm", "module m", kG.module, 0, 1000, true, false),
    count("teeth", "number of teeth z", kG.teeth, 4, 1000),
    ranged("pressure_angle", "deg", "pressure angle", kG.pressure_angle, 10, 35),
    ranged("shift", "", "profile shift coefficient (x module)", kG.shift, -1, 1),
    nonnegative_mm("backlash", "taken off the tooth along the pitch circle", kG.backlash),
    ranged("clearance", "", "bottom clearance coefficient (x module)", kG.clearance, 0, 1),
    ranged("thickness", "mm", "face width, from z = 0", 6, 0, 1e5, true, false),
    ranged("helix_angle", "deg", "helix angle (0: spur; > 0 right-handed)", 0, -45, 45),
    flag("herringbone", "double-helical: the twist reverses at mid face"),
    ranged("fillet", "", "root fillet radius coefficient (x module)", kG.fillet, 0, 1)};
constexpr P kRack[] = {
    ranged("module", "mm", "module m", kR.module, 0, 1000, true, false),
    count("teeth", "number of teeth", kR.teeth, 1, 10000),
    ranged("pressure_angle", "deg", "pressure angle", kR.pressure_angle, 10, 35),
    nonnegative_mm("backlash", "taken off the tooth along the pitch line", kR.backlash),
    ranged("clearance", "", "bottom clearance coefficient (x module)", kR.clearance, 0, 1),
    ranged("thickness", "mm", "face width, from z = 0", 6, 0, 1e5, true, false),
    positive_mm("height", "from the back (y = 0) to the pitch line", kR.height),
    ranged("fillet", "", "root fillet radius coefficient (x module)", kR.fillet, 0, 1)};

constexpr BevelGear kB{};
constexpr P kBevel[] = {
    ranged("module", "mm", "module m at the heel (outer end)", kB.module, 0, 1000, true, false),
    count("teeth", "number of teeth z", kB.teeth, 4, 1000),
    ranged("pressure_angle", "deg", "pressure angle", kB.pressure_angle, 10, 35),
    ranged("pitch_angle", "deg", "pitch cone angle (from the axis)", kB.pitch_angle, 5, 85),
    positive_mm("face_width", "along the pitch cone's line, below the cone distance",
                kB.face_width),
    nonnegative_mm("backlash", "taken off the tooth along the heel pitch circle", kB.backlash),
    ranged("clearance", "", "bottom clearance coefficient (x module)", kB.clearance, 0, 1),
    ranged("fillet", "", "root fillet radius coefficient (x module)", kB.fillet, 0, 1),
    count("flank", "tooth flank: 0 spherical involute, 1 Tredgold's back-cone approximation",
          double(int(kB.flank)), 0, 1)};

constexpr P kCapsule[] = {positive_mm("r", "radius"),
                          positive_mm("h", "length of the straight part, from z = 0")};

constexpr std::span<const P> none() {
  return {};
}

using enum Native;
// Which exporter builds what (step, openscad). R-booleans describe the same solid as the sharp
// ones (R∪ < 0 exactly where min < 0), so both exporters build them as sharp booleans.
constexpr NativeSupport kBoth{Yes, Yes};
constexpr NativeSupport kStepOnly{Yes, No};
constexpr NativeSupport kMeshed{No, No};
// Exact in STEP only for some nodes: a quadric that is an ellipsoid, cylinder or cone; a
// helical sweep of a profile clear of the axis; a round whose operands meet at right angles.
constexpr NativeSupport kStepChecked{Checked, No};

const NodeKindInfo kTable[] = {
    {NodeKind::Sphere, "sphere", "ball centred on the origin (exact distance)", kSphere,
     Arity::Leaf, 0, kBoth},
    {NodeKind::Ellipsoid, "ellipsoid", "ellipsoid centred on the origin, axes along x, y, z",
     kEllipsoid, Arity::Leaf, 0, kBoth},
    {NodeKind::Box, "box", "box centred on the origin (exact distance)", kBox, Arity::Leaf, 0,
     kBoth},
    {NodeKind::Cylinder, "cylinder", "cylinder about z from z = 0 to z = h (exact distance)",
     kCylinder, Arity::Leaf, 0, kBoth},
    {NodeKind::Cone, "cone", "cone or frustum about z from z = 0 to z = h", kCone, Arity::Leaf, 0,
     kBoth},
    {NodeKind::Torus, "torus", "ring torus about z (exact distance)", kTorus, Arity::Leaf, 0,
     kBoth},
    {NodeKind::HalfSpace, "half_space", "the half-space n.p <= d (exact distance)", kHalfSpace,
     Arity::Leaf, 0, kStepOnly},
    {NodeKind::Quadric, "quadric", "general quadric of paper eq. 1-2 (F <= 0 inside)", kQuadric,
     Arity::Leaf, 0, kStepChecked},
    {NodeKind::Implicit, "implicit", "the solid F(x, y, z) < 0 of a formula", none(), Arity::Leaf,
     1, kMeshed},
    {NodeKind::Explicit, "explicit", "the solid between z = base and z = f(x, y) over a domain",
     kExplicit, Arity::Leaf, 1, kMeshed},
    {NodeKind::Parametric, "parametric", "the solid bounded by a surface r(u, v)", kParametric,
     Arity::Leaf, 3, kMeshed},
    {NodeKind::ParametricEllipsoid, "parametric_ellipsoid", "paper eq. 4", kParEllipsoid,
     Arity::Leaf, 3, kMeshed},
    {NodeKind::ParametricCylinder, "parametric_cylinder", "paper eq. 5, capped", kParCylinder,
     Arity::Leaf, 3, kMeshed},
    {NodeKind::ParametricCone, "parametric_cone", "paper eq. 6, capped", kParCone, Arity::Leaf, 3,
     kMeshed},
    {NodeKind::ParametricTorus, "parametric_torus", "paper eq. 9", kParTorus, Arity::Leaf, 3,
     kMeshed},
    {NodeKind::ParametricSeashell, "parametric_seashell", "paper eq. 10, the seashell",
     kParSeashell, Arity::Leaf, 3, kMeshed},
    {NodeKind::Union, "union", "union (min) of the shapes", none(), Arity::Many, 0, kBoth},
    {NodeKind::Intersection, "intersection", "intersection (max) of the shapes", none(),
     Arity::Many, 0, kBoth},
    {NodeKind::Difference, "difference", "the first shape minus every later one", none(),
     Arity::Many, 0, kBoth},
    {NodeKind::RUnion, "r_union", "R-function union (smooth field, sharp edge)", none(),
     Arity::Many, 0, kBoth},
    {NodeKind::RIntersection, "r_intersection", "R-function intersection", none(), Arity::Many, 0,
     kBoth},
    {NodeKind::RDifference, "r_difference", "R-function difference, left to right", none(),
     Arity::Many, 0, kBoth},
    {NodeKind::SuperEllipticUnion, "super_elliptic_union", "paper eq. 12: blended union",
     kSuperElliptic, Arity::Two, 0, kMeshed},
    {NodeKind::SuperEllipticIntersection, "super_elliptic_intersection",
     "paper eq. 12: blended intersection", kSuperElliptic, Arity::Two, 0, kMeshed},
    {NodeKind::DisplacementUnion, "displacement_union", "displacement blend union", kDisplacement,
     Arity::Two, 0, kMeshed},
    {NodeKind::DisplacementIntersection, "displacement_intersection",
     "displacement blend intersection", kDisplacement, Arity::Two, 0, kMeshed},
    {NodeKind::RoundUnion, "round_union", "union with a rolling-ball-like fillet", kRound,
     Arity::Two, 0, kStepChecked},
    {NodeKind::RoundIntersection, "round_intersection", "intersection with a round", kRound,
     Arity::Two, 0, kStepChecked},
    {NodeKind::RoundDifference, "round_difference", "difference with a round", kRound, Arity::Two,
     0, kStepChecked},
    {NodeKind::Translate, "translate", "the shape moved", kTranslate, Arity::One, 0, kBoth},
    {NodeKind::Rotate, "rotate", "the shape turned about an axis through the origin", kRotate,
     Arity::One, 0, kBoth},
    {NodeKind::Scale, "scale", "the shape scaled per axis", kScale, Arity::One, 0, kBoth},
    {NodeKind::Shear, "shear", "the shape sheared (unit diagonal)", kShear, Arity::One, 0, kBoth},
    {NodeKind::Affine, "affine", "the shape under an affine map (3 x 4 rows)", kAffine, Arity::One,
     0, kBoth},
    {NodeKind::PolarArray, "polar_array", "copies turned about z", kPolar, Arity::One, 0, kBoth},
    {NodeKind::LinearArray, "linear_array", "copies moved by multiples of a step", kLinear,
     Arity::One, 0, kBoth},
    {NodeKind::Offset, "offset", "the solid grown by d (field F - d)", kOffset, Arity::One, 0,
     kMeshed},
    {NodeKind::Shell, "shell", "the solid hollowed to a wall of thickness t", kShell, Arity::One, 0,
     kMeshed},
    {NodeKind::HelicalSweep, "helical_sweep",
     "a profile in the half-plane y = 0, x > 0 swept along a right-handed helix about z", kHelix,
     Arity::One, 0, kStepChecked},
    {NodeKind::InvoluteGear, "involute_gear", "external involute gear about z (spur, helical)",
     kGear, Arity::Leaf, 0, kBoth},
    {NodeKind::Rack, "rack", "straight rack along +x", kRack, Arity::Leaf, 0, kBoth},
    {NodeKind::Capsule, "capsule", "cylinder with hemispherical ends about z", kCapsule,
     Arity::Leaf, 0, kMeshed},
    {NodeKind::BevelGear, "bevel_gear",
     "straight bevel gear about z, back on z = 0, apex up (spherical involute teeth)", kBevel,
     Arity::Leaf, 0, kStepChecked},
};

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return format_number(v);
}

}  // namespace

bool ParamInfo::accepts(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return type == ParamType::Real || v == std::floor(v);
}

std::string ParamInfo::range_text() const {
  if (type == ParamType::Flag) return "0 or 1";
  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on chained operator+ here.
  std::string s(lo_open ? "(" : "[");
  s.append(number_text(lo)).append(", ").append(number_text(hi)).append(hi_open ? ")" : "]");
  if (!unit.empty()) s.append(" ").append(unit);
  if (type == ParamType::Count) s.append(", whole");
  return s;
}

const ParamInfo* NodeKindInfo::param(std::string_view n) const {
  for (const ParamInfo& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

const NodeKindInfo& info(NodeKind kind) {
  for (const auto& k : kTable)
    if (k.kind == kind) return k;
  throw std::logic_error("frep: node kind without a table entry");
}

const NodeKindInfo* find_kind(std::string_view name) {
  for (const auto& k : kTable)
    if (k.name == name) return &k;
  return nullptr;
}

std::span<const NodeKindInfo> all_kinds() {
  return kTable;
}

void check_params(NodeKind kind, std::span<const double> params) {
  const NodeKindInfo& k = info(kind);
  const std::string owner(k.name);
  if (params.size() != k.params.size())
    throw Error(ErrorCode::InvalidParameter, owner,
                owner + ": " + std::to_string(params.size()) +
                    " parameters given; valid: " + std::to_string(k.params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) {
    const ParamInfo& p = k.params[i];
    if (!p.accepts(params[i]))
      throw_out_of_range(owner, std::string(p.name), params[i], p.range_text());
  }
}

}  // namespace frep::model
