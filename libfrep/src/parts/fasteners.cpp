// SPDX-License-Identifier: MIT
// Part family: ISO metric fasteners — hex bolt (ISO 4014), hex screw (ISO 4017), socket head cap
// screw (ISO 4762), hex nut (ISO 4032) and plain washer (ISO 7089), with ISO 68-1 threads
// toleranced per ISO 965-1, ISO 261 fine pitches, left-hand threads and ISO 3508 run-outs.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "families.hpp"
#include "frep/error.hpp"
#include "frep/model/booleans.hpp"
#include "frep/model/primitives.hpp"
#include "frep/model/sweep.hpp"
#include "frep/model/transforms.hpp"
#include "frep/parts/fasteners.hpp"
#include "part_util.hpp"

namespace frep::parts {
namespace {

using model::Shape;

Material steel() {
  return detail::material("steel");
}

constexpr double kSqrt3 = std::numbers::sqrt3;

// A broken invariant of the thread geometry: a bug of this file, not of the input.
void require_geometry(bool ok, const char* what) {
  if (!ok)
    throw Error(ErrorCode::Unsupported, "thread", std::string("parts: thread geometry: ") + what);
}

// --- sizes ----------------------------------------------------------------------------------

// The sizes (MetricSize: frep/parts/fasteners.hpp).
constexpr MetricSize kSizes[] = {
    // d  P     fine            s    k     dw     c    r     m     dk  k   s   t    d1   d2  h
    {3, 0.5, {0.35}, 5.5, 2, 4.57, 0.4, 0.1, 2.4, 5.5, 3, 2.5, 1.3, 3.2, 7, 0.5},
    {4, 0.7, {0.5}, 7, 2.8, 5.88, 0.4, 0.2, 3.2, 7, 4, 3, 2, 4.3, 9, 0.8},
    {5, 0.8, {0.5}, 8, 3.5, 6.88, 0.5, 0.2, 4.7, 8.5, 5, 4, 2.5, 5.3, 10, 1},
    {6, 1, {0.75}, 10, 4, 8.88, 0.5, 0.25, 5.2, 10, 6, 5, 3, 6.4, 12, 1.6},
    {8, 1.25, {1, 0.75}, 13, 5.3, 11.63, 0.6, 0.4, 6.8, 13, 8, 6, 4, 8.4, 16, 1.6},
    {10, 1.5, {1.25, 1, 0.75}, 16, 6.4, 14.63, 0.6, 0.4, 8.4, 16, 10, 8, 5, 10.5, 20, 2},
    {12, 1.75, {1.5, 1.25, 1}, 18, 7.5, 16.63, 0.6, 0.6, 10.8, 18, 12, 10, 6, 13, 24, 2.5},
    {14, 2, {1.5, 1.25, 1}, 21, 8.8, 19.64, 0.6, 0.6, 12.8, 21, 14, 12, 7, 15, 28, 2.5},
    {16, 2, {1.5, 1}, 24, 10, 22.49, 0.8, 0.6, 14.8, 24, 16, 14, 8, 17, 30, 3},
    {18, 2.5, {2, 1.5, 1}, 27, 11.5, 25.34, 0.8, 0.6, 15.8, 27, 18, 14, 9, 19, 34, 3},
    {20, 2.5, {2, 1.5, 1}, 30, 12.5, 28.19, 0.8, 0.8, 18, 30, 20, 17, 10, 21, 37, 3},
    {22, 2.5, {2, 1.5, 1}, 34, 14, 31.71, 0.8, 0.8, 19.4, 33, 22, 17, 11, 23, 39, 3},
    {24, 3, {2, 1.5, 1}, 36, 15, 33.61, 0.8, 0.8, 21.5, 36, 24, 19, 12, 25, 44, 4},
};

const MetricSize& metric_size(const std::string& part, double size) {
  for (const auto& m : kSizes)
    if (m.d == size) return m;
  std::string list;
  for (const auto& m : kSizes) list += (list.empty() ? "" : ", ") + std::to_string(m.d);
  detail::reject(part, "size", size, "is not an ISO 261 size", "one of M" + list);
}

// The pitch asked for: 0 is the coarse pitch, anything else one of ISO 261's for the size.
double metric_pitch(const std::string& part, const MetricSize& ms, double pitch) {
  if (pitch == 0 || pitch == ms.pitch) return ms.pitch;
  std::string list = "0 (coarse " + format_number(ms.pitch) + ")";
  for (double f : ms.fine) {
    if (f == 0) break;
    if (f == pitch) return f;
    list += ", " + format_number(f);
  }
  detail::reject(part, "pitch", pitch, "is not an ISO 261 pitch of M" + std::to_string(ms.d), list);
}

// --- ISO 965-1 tolerances -------------------------------------------------------------------

// The tolerance classes offered, by the value of the `tolerance_class` parameter. External: the
// ISO 965-1 medium classes 6g (the default), 6h, 6f, 6e, the fine 4h and the coarse 8g; internal:
// 6H (the default), 6G, 5H, 4H, 7H. `none` is the ISO 68-1 basic profile.
struct ToleranceClass {
  const char* name;
  int grade;      // tolerance grade of the pitch diameter (and of the crest diameter)
  char position;  // fundamental deviation: e, f, g, h (external), G, H (internal), 0: none
};
constexpr ToleranceClass kExternalClasses[] = {{"6g", 6, 'g'}, {"6h", 6, 'h'}, {"6f", 6, 'f'},
                                               {"6e", 6, 'e'}, {"4h", 4, 'h'}, {"8g", 8, 'g'},
                                               {"none", 0, 0}};
constexpr ToleranceClass kInternalClasses[] = {{"6H", 6, 'H'}, {"6G", 6, 'G'}, {"5H", 5, 'H'},
                                               {"4H", 4, 'H'}, {"7H", 7, 'H'}, {"none", 0, 0}};

template <std::size_t N>
std::string class_doc(const ToleranceClass (&classes)[N]) {
  std::string doc = "ISO 965-1 tolerance class:";
  for (std::size_t i = 0; i < N; ++i)
    doc += std::string(i ? "," : "") + " " + std::to_string(i) + " " + classes[i].name;
  return doc + " (basic ISO 68-1 profile)";
}

// The tolerance class as an option named by its classes ("6g", ..., "none").
template <std::size_t N>
Parameter class_parameter(const ToleranceClass (&classes)[N]) {
  std::vector<std::string> names;
  for (const ToleranceClass& c : classes) names.push_back(c.name);
  return enumeration("tolerance_class", 0, std::move(names), class_doc(classes));
}

// ISO 965-1 clause 9: the fundamental deviations (µm) es = −(50 + 11P) for e, −(30 + 11P) for
// f, −(15 + 11P) for g, 0 for h; EI = +(15 + 11P) for G, 0 for H.
double fundamental_deviation_um(char position, double P) {
  switch (position) {
    case 'e':
      return -(50 + 11 * P);
    case 'f':
      return -(30 + 11 * P);
    case 'g':
      return -(15 + 11 * P);
    case 'G':
      return 15 + 11 * P;
    default:
      return 0;
  }
}

// ISO 965-1 clause 9: the grade 6 pitch diameter tolerance of an external thread,
// Td2(6) = 90 P^0.4 d^0.1 µm, d the geometric mean of the limits of the nominal diameter range
// (ISO 965-1 table 1: ... 2.8, 5.6, 11.2, 22.4, 45 ...).
double td2_grade6_um(double d, double P) {
  constexpr double kRanges[] = {0.99, 1.4, 2.8, 5.6, 11.2, 22.4, 45, 90, 180, 355};
  double lo = kRanges[0], hi = kRanges[1];
  for (std::size_t i = 1; i + 1 < std::size(kRanges) && d > kRanges[i]; ++i)
    lo = kRanges[i], hi = kRanges[i + 1];
  return 90 * std::pow(P, 0.4) * std::pow(std::sqrt(lo * hi), 0.1);
}

double grade_factor(int grade, std::initializer_list<std::pair<int, double>> table) {
  for (const auto& [g, f] : table)
    if (g == grade) return f;
  return 1;
}

// The diameters a thread is built with (mm), at the middle of its ISO 965-1 tolerance zones.
struct ThreadSize {
  double P;
  double major;  // external: crest diameter d; internal: root diameter (past the basic D)
  double pitch;  // d2 / D2
  double minor;  // external: root d3 (at the bottom of the H/6 root round); internal: crest D1
  bool left_hand;
};

// External thread of nominal d, pitch P: ISO 68-1 basic dimensions d2 = d − 0.649519 P,
// d3 = d − 1.226869 P (root round R = H/6 tangent to the flanks), moved by es and half the
// tolerances Td2 (grade factors 4: 0.63, 6: 1, 8: 1.6) and Td (Td(6) = 180 P^(2/3) − 3.15/√P µm,
// grade factors 4: 0.63, 8: 1.6): the flanks and the root follow the pitch diameter, the crest
// the major diameter.
ThreadSize external_thread(double d, double P, const ToleranceClass& tc, bool left_hand) {
  ThreadSize t{P, d, d - 0.649519 * P, d - 1.226869 * P, left_hand};
  if (tc.position == 0) return t;
  const double es = fundamental_deviation_um(tc.position, P) / 1000;
  const double td2 = grade_factor(tc.grade, {{4, 0.63}, {8, 1.6}}) * td2_grade6_um(d, P) / 1000;
  const double td = grade_factor(tc.grade, {{4, 0.63}, {8, 1.6}}) *
                    (180 * std::cbrt(P * P) - 3.15 / std::sqrt(P)) / 1000;
  t.major += es - td / 2;
  t.pitch += es - td2 / 2;
  t.minor += es - td2 / 2;
  return t;
}

// Internal thread of nominal D, pitch P: basic D2 = D − 0.649519 P, D1 = D − 1.082532 P, moved
// by EI and half the tolerances TD2 (ISO 965-1: TD2 = 0.85, 1.06, 1.32, 1.7 × Td2(6) for grades
// 4, 5, 6, 7) and TD1 (TD1(6) = 433 P − 190 P^1.22 µm for P < 1, 230 P^0.7 for P >= 1; grade
// factors 4: 0.63, 5: 0.8, 7: 1.25): the flanks and the root follow the pitch diameter (the root
// stays H/8 inside the fundamental triangle, beyond the basic D), the crest the minor diameter.
ThreadSize internal_thread(double D, double P, const ToleranceClass& tc, bool left_hand) {
  ThreadSize t{P, D, D - 0.649519 * P, D - 1.082532 * P, left_hand};
  if (tc.position == 0) return t;
  const double ei = fundamental_deviation_um(tc.position, P) / 1000;
  const double td2 = grade_factor(tc.grade, {{4, 0.85}, {5, 1.06}, {6, 1.32}, {7, 1.7}}) *
                     td2_grade6_um(D, P) / 1000;
  const double td1_6 = P < 1 ? 433 * P - 190 * std::pow(P, 1.22) : 230 * std::pow(P, 0.7);
  const double td1 = grade_factor(tc.grade, {{4, 0.63}, {5, 0.8}, {7, 1.25}}) * td1_6 / 1000;
  t.major += ei + td2 / 2;
  t.pitch += ei + td2 / 2;
  t.minor += ei + td1 / 2;
  return t;
}

const ToleranceClass& tolerance_class(const Values& v, bool internal) {
  const int i = detail::whole(v, "tolerance_class");
  return internal ? kInternalClasses[i] : kExternalClasses[i];
}

// ISO 3508 thread run-out x max, normal length: about 2.5 P (1.25 mm for P 0.5, 3.2 mm for
// P 1.25, 7.5 mm for P 3).
double run_out(double P) {
  return 2.5 * P;
}

// --- thread geometry ------------------------------------------------------------------------

// The start and turns of a helix of thread_helix(), and the z range [lo, hi] its ridge takes with
// a pitch more at both ends: a core cylinder over that range lets the STEP lowering build core
// and ridge as one solid (lower_exact.cpp, threaded_core()).
struct HelixSpan {
  double start, turns, lo, hi;
};
HelixSpan helix_span(const ThreadSize& t, double offset, double z0, double z1, double turn) {
  const double P = t.P;
  const double start = offset + P * (std::floor((z0 - offset) / P) - 1);
  const double turns = std::ceil((z1 - start) / P) + 1;
  const double lift = start + P * turn / 360;
  return {start, turns, lift - 1.5 * P, lift + (turns + 1.5) * P};
}

// Sweeps `profile` (in the half-plane y = 0, centred on z = 0 at angle 0) along the thread's
// helix so that it is centred on z = offset + k·P at angle 0 for every whole k from below z0 to
// above z1; a left-hand thread is the mirror image in the plane y = 0 (the same phase at
// angle 0, the other sense). The sweep's end faces lie at the angle `turn` (deg; the sweep is
// lifted turn/360 P to keep the phase): OCCT 7.6's booleans of a sweep with the cylinders and
// cones around it are right for some of these angles only, which the STEP tests check.
Shape thread_helix(const Shape& profile, const ThreadSize& t, double offset, double z0, double z1,
                   double turn) {
  const double P = t.P;
  const HelixSpan span = helix_span(t, offset, z0, z1, turn);
  const Shape helix = model::translate(
      model::rotate(model::helical_sweep(profile, P, span.turns), Vec3::UnitZ(), turn), 0, 0,
      span.start + P * turn / 360);
  return t.left_hand ? model::scale(helix, Vec3(1, -1, 1)) : helix;
}

// The space between two ridges of an external thread, centred on z = 0: the 60° vee whose flanks
// pass through the pitch radius at z = ±P/4, closed at the bottom by the ISO 68-1 root round of
// radius R = H/6 tangent to both flanks, open a little past the crest radius.
Shape external_groove(const ThreadSize& t) {
  const double P = t.P, H = kSqrt3 / 2 * P, R = H / 6;
  const double apex = t.pitch / 2 - kSqrt3 / 4 * P;  // the vee's (virtual) apex radius
  const double centre = apex + 2 * R;                // the round's centre, 2R above the apex
  const double tangent = centre - R / 2;             // the round meets the flanks here
  const double outer = apex + 0.95 * H;              // the vee is 0.95 P wide there
  require_geometry(outer > t.major / 2, "the groove does not reach past the crest");
  const Shape vee = model::intersect(
      {model::translate(model::box(outer - tangent, 1, 0.97 * P), (outer + tangent) / 2, 0, 0),
       model::half_space(Vec3(-1, 0, kSqrt3), -apex),
       model::half_space(Vec3(-1, 0, -kSqrt3), -apex)});
  const Shape round =
      model::translate(model::rotate(model::cylinder(R, 1), Vec3::UnitX(), 90), centre, 0.5, 0);
  return model::unite(vee, round);
}

// The ridge of an external thread, centred on z = 0: the material between the grooves centred
// on z = ±P/2, from inside the core up to the crest. It stops δ short of the grooves' centres so
// that windings do not touch; the core fills the root there, δ²/2R above d3/2 (δ = P/200:
// 8.7e-5 P; a narrower slit makes OCCT 7.6 fuse the windings wrongly).
Shape external_ridge(const ThreadSize& t, double delta) {
  const double P = t.P, r_crest = t.major / 2, r_in = t.minor / 2 - P / 16;
  const Shape box =
      model::translate(model::box(r_crest - r_in, 1, P - 2 * delta), (r_crest + r_in) / 2, 0, 0);
  const Shape groove = external_groove(t);
  return model::subtract(model::subtract(box, model::translate(groove, 0, 0, P / 2)),
                         model::translate(groove, 0, 0, -P / 2));
}

// The threaded part of an external thread from z0 to z1: the core (the root diameter) and the
// ridge's helix, complete above z_full and running out below it: the rod of the crest diameter
// is given back inside a cone of radius d3/2 at z_full that reaches the crest at z_full − x
// (ISO 3508), the incomplete thread. The ridges are centred on z = k·P at angle 0, so a nut in
// its own frame screws on at any whole number of pitches. (Fused, not cut: OCCT 7.6 cuts a
// helical groove from a cylinder only in some phases.) The core reaches down to z_floor at most,
// inside what the rod is fused to. Returned as the parts to unite: the core, the ridge's helix
// and, when there is a run-out, the run-out's solid of revolution (the caller fuses it with the
// head's solids first, so that the exact lowering's fuse with the threaded core is one).
std::vector<Shape> external_thread_rod(const ThreadSize& t, double z0, double z_full, double z1,
                                       double z_floor) {
  const double P = t.P, H = kSqrt3 / 2 * P, R = H / 6, delta = P / 200;
  const double r_crest = t.major / 2, r_root = t.minor / 2;
  const double r_core = r_root + (R - std::sqrt(R * R - delta * delta));
  const double z_ridge = std::max(z0, z_full - run_out(P));
  const Shape ridge = thread_helix(external_ridge(t, delta), t, 0, z_ridge, z1, 0);
  // Down into the head (z0 is inside it) and up past the tip, which the end chamfer trims.
  const HelixSpan span = helix_span(t, 0, z_ridge, z1, 0);
  const double c0 = std::max(std::min(z0, span.lo), z_floor);
  const double c1 = std::max(z1 + P, span.hi);
  const Shape core = model::translate(model::cylinder(r_core, c1 - c0), 0, 0, c0);
  std::vector<Shape> parts = {core, ridge};
  if (z_full > z0) {
    const double slope = (r_crest - r_root) / run_out(P);
    const double z_lo = std::min(z0, z_full - run_out(P)) - P;
    const double r_lo = r_root + slope * (z_full - z_lo);
    const Shape cone = model::translate(model::cone(r_lo, r_root, z_full - z_lo), 0, 0, z_lo);
    parts.push_back(
        model::intersect(cone, model::translate(model::cylinder(r_crest, z_full - z0), 0, 0, z0)));
  }
  return parts;
}

// The hole of an internal thread from z0 to z1: a bore of the crest (minor) diameter and the
// space the mating ridge takes, a trapezoid with flanks through the pitch radius at z = ±P/4,
// flat at the root (H/8 inside the fundamental triangle's apex). Centred on z = k·P at angle 0.
Shape internal_thread_hole(const ThreadSize& t, double z0, double z1) {
  const double P = t.P, H = kSqrt3 / 2 * P;
  const double apex = t.pitch / 2 + kSqrt3 / 4 * P;  // outer apex of the ridge's triangle
  const double r_root = apex - H / 8, r_crest = t.minor / 2;
  const double r_in = r_crest - P / 16;  // into the bore, so the two fuse
  require_geometry((apex - r_in) / kSqrt3 < 0.45 * P, "the ridge is wider than its box");
  const Shape ridge = model::intersect(
      {model::translate(model::box(r_root - r_in, 1, 0.9 * P), (r_root + r_in) / 2, 0, 0),
       model::half_space(Vec3(1, 0, kSqrt3), apex), model::half_space(Vec3(1, 0, -kSqrt3), apex)});
  const HelixSpan span = helix_span(t, 0, z0, z1, 45);
  const double c0 = std::min(z0, span.lo), c1 = std::max(z1, span.hi);
  const Shape bore = model::translate(model::cylinder(r_crest, c1 - c0), 0, 0, c0);
  return model::unite(bore, thread_helix(ridge, t, 0, z0, z1, 45));
}

// --- heads ----------------------------------------------------------------------------------

// Hexagonal prism, across flats s, from z = z0 to z0 + h, flats normal to x at 0°, 60°, 120°,
// with 30° chamfers on the faces asked for (starting on the across-flats circle).
Shape hex_prism(double s, double z0, double h, bool chamfer_low, bool chamfer_high) {
  const Shape slab = model::translate(model::box(s, 2 * s, h), 0, 0, z0 + h / 2);
  std::vector<Shape> parts = {slab, model::rotate(slab, Vec3::UnitZ(), 60),
                              model::rotate(slab, Vec3::UnitZ(), 120)};
  const double grow = h * kSqrt3;  // radius gained over the height at 30° to the face
  if (chamfer_low) parts.push_back(model::translate(model::cone(s / 2, s / 2 + grow, h), 0, 0, z0));
  if (chamfer_high)
    parts.push_back(model::translate(model::cone(s / 2 + grow, s / 2, h), 0, 0, z0));
  return model::intersect(parts);
}

// The concave fillet of radius r between a shank of radius rs along +z and the bearing face
// z = 0: the ring rs <= ρ <= rs + r, 0 <= z <= r outside the torus rolling in the corner (the
// ring starts a little inside the shank and reaches down into the head, so it shares no face
// with either).
Shape under_head_fillet(double rs, double r) {
  const Shape ring =
      model::subtract(model::translate(model::cylinder(rs + r, 2 * r), 0, 0, -r),
                      model::translate(model::cylinder(rs - 0.01, 2 * r + 2), 0, 0, -r - 1));
  return model::subtract(ring, model::translate(model::torus(rs + r, r), 0, 0, r));
}

// A hex head of ISO 4014/4017 below z = 0: the prism from −k to −c, chamfered at the top, on a
// washer face of diameter dw and height c (the washer face cylinder reaches into the prism, so
// the two share no face).
Shape hex_head(const MetricSize& ms) {
  return model::unite(hex_prism(ms.s, -ms.k, ms.k - ms.c, true, false),
                      model::translate(model::cylinder(ms.dw / 2, ms.k / 2), 0, 0, -ms.k / 2));
}

// A screw: its head (below z = 0) and its shank from z_head (inside the head) to L: the
// threaded rod with its complete thread from z_full up (run-out below, a plain shank of the
// crest diameter under it), the under-head fillet r, and the ISO 4753 chamfered end (45°, to
// below the root), a cone wide enough to hold the head, intersected last. The head, the fillet
// and the run-out are united first, apart from the core and its thread: the exact lowering then
// fuses the threaded core (one solid of many swept faces) once instead of twice (0.3-0.5 s of
// an M8 bolt).
Shape screw(const Shape& head, const ThreadSize& t, double L, double z_full, double r_fillet,
            double z_head, double z_top) {
  const double r_end = t.minor / 2 - t.P / 8, h = L - z_top + 1;
  const Shape tip = model::translate(model::cone(r_end + h, r_end, h), 0, 0, z_top - 1);
  std::vector<Shape> rod = external_thread_rod(t, z_head, z_full, L, z_top + 0.1);
  std::vector<Shape> around = {head, under_head_fillet(t.major / 2, r_fillet)};
  around.insert(around.end(), rod.begin() + 2, rod.end());
  return model::intersect(model::unite({rod[0], rod[1], model::unite(around)}), tip);
}

ThreadSize bolt_thread(const std::string& part, const MetricSize& ms, const Values& v) {
  const double P = metric_pitch(part, ms, v.at("pitch"));
  return external_thread(ms.d, P, tolerance_class(v, false), detail::whole(v, "left_hand") != 0);
}

// The thread length b asked for (0: `iso_b`), at most the length and at least two pitches.
double thread_length(const std::string& part, const Values& v, double iso_b, double P) {
  const double L = v.at("length");
  double b = v.at("thread_length");
  if (b > L)
    detail::reject(part, "thread_length", b, "is longer than length = " + format_number(L),
                   "0 (ISO default) or <= length");
  if (b == 0) {
    if (L < run_out(P) + 2 * P)
      detail::reject(
          part, "length", L,
          "leaves less than two pitches above the ISO 3508 run-out " + format_number(run_out(P)),
          ">= " + detail::ceil3(run_out(P) + 2 * P) + " (or thread_length <= length)");
    b = std::min(iso_b, L - run_out(P));  // short screws: threaded up to the run-out
  }
  if (b < 2 * P)
    detail::reject(part, "thread_length", b, "is shorter than two pitches",
                   "0 (ISO default) or >= " + format_number(2 * P));
  return b;
}

std::vector<Parameter> screw_parameters(bool with_thread_length, const std::string& b_doc) {
  std::vector<Parameter> p = {
      {"size", 8, 3, 24, "", "nominal diameter d, M3..M24 (ISO 261)", true},
      {"pitch", 0, 0, 3, "mm", "thread pitch P (0: the ISO 261 coarse pitch; else a fine one)"},
      {"length", 30, 4, 1000, "mm", "nominal length l, under the head"},
  };
  if (with_thread_length)
    p.push_back({"thread_length", 0, 0, 1000, "mm",
                 "complete thread length b from the tip (0: " + b_doc + "); at most length"});
  p.push_back(class_parameter(kExternalClasses));
  p.push_back({"left_hand", 0, 0, 1, "", "1: left-hand thread (LH)", true});
  return p;
}

Part hex_bolt_part() {
  return {"hex_bolt",
          "ISO 4014 hex head bolt, ISO 68-1 thread toleranced per ISO 965-1; head below z = 0, "
          "shank up to z = length",
          screw_parameters(true, "ISO 4014 b = 2d + 6 / 2d + 12 / 2d + 25"), [](const Values& v) {
            const MetricSize& ms = metric_size("hex_bolt", v.at("size"));
            const ThreadSize t = bolt_thread("hex_bolt", ms, v);
            const double d = ms.d, L = v.at("length");
            const double b = thread_length("hex_bolt", v,
                                           2 * d + (L <= 125   ? 6
                                                    : L <= 200 ? 12
                                                               : 25),
                                           t.P);
            const Shape s = screw(hex_head(ms), t, L, L - b, ms.r, -ms.c / 2, -ms.k);
            return std::vector<Body>{{"bolt", s, steel()}};
          }};
}

Part hex_screw_part() {
  return {"hex_screw",
          "ISO 4017 hex head screw, threaded up to the head (run-out a <= 3P); head below z = 0",
          screw_parameters(false, ""), [](const Values& v) {
            const MetricSize& ms = metric_size("hex_screw", v.at("size"));
            const ThreadSize t = bolt_thread("hex_screw", ms, v);
            const double L = v.at("length");
            if (L < run_out(t.P) + 2 * t.P)
              detail::reject("hex_screw", "length", L, "leaves less than two complete pitches",
                             ">= " + detail::ceil3(run_out(t.P) + 2 * t.P));
            const Shape s = screw(hex_head(ms), t, L, run_out(t.P), ms.r, -ms.c / 2, -ms.k);
            return std::vector<Body>{{"screw", s, steel()}};
          }};
}

Part socket_head_cap_screw_part() {
  return {"socket_head_cap_screw",
          "ISO 4762 hexagon socket head cap screw; head below z = 0 (socket from z = -k), shank "
          "up to z = length",
          screw_parameters(true, "ISO 4762 b = 2d + 12"), [](const Values& v) {
            const std::string part = "socket_head_cap_screw";
            const MetricSize& ms = metric_size(part, v.at("size"));
            const ThreadSize t = bolt_thread(part, ms, v);
            const double L = v.at("length"), k = ms.k_socket, s = ms.s_socket, depth = ms.t_socket;
            const double b = thread_length(part, v, 2 * ms.d + 12, t.P);
            // The hexagon socket to its depth t, then a 120° cone (the drill point) under it.
            const double cone_h = s / 2 / kSqrt3;
            const Shape socket =
                model::unite(hex_prism(s, -k - 1, depth + 1, false, false),
                             model::translate(model::cone(s / 2, 0, cone_h), 0, 0, -k + depth));
            const Shape head = model::translate(model::cylinder(ms.dk / 2, k), 0, 0, -k);
            const Shape body = model::subtract(screw(head, t, L, L - b, ms.r, -k / 2, -k), socket);
            return std::vector<Body>{{"screw", body, steel()}};
          }};
}

Part hex_nut_part() {
  return {
      "hex_nut",
      "ISO 4032 hex nut, ISO 68-1 thread toleranced per ISO 965-1, from z = 0 to its height m",
      {{"size", 8, 3, 24, "", "nominal diameter D, M3..M24 (ISO 261)", true},
       {"pitch", 0, 0, 3, "mm", "thread pitch P (0: the ISO 261 coarse pitch; else a fine one)"},
       class_parameter(kInternalClasses),
       {"left_hand", 0, 0, 1, "", "1: left-hand thread (LH)", true}},
      [](const Values& v) {
        const MetricSize& ms = metric_size("hex_nut", v.at("size"));
        const double P = metric_pitch("hex_nut", ms, v.at("pitch"));
        const ThreadSize t =
            internal_thread(ms.d, P, tolerance_class(v, true), detail::whole(v, "left_hand") != 0);
        const double h = ms.m;
        // 90° countersinks to a little over the major diameter on both faces.
        const double rc = ms.d / 2.0 + P / 4;
        const Shape sink_low = model::translate(model::cone(rc + 1, 0, rc + 1), 0, 0, -1);
        const Shape sink_high = model::translate(model::cone(0, rc + 1, rc + 1), 0, 0, h - rc);
        const Shape hole = model::unite({internal_thread_hole(t, -1, h + 1), sink_low, sink_high});
        return std::vector<Body>{
            {"nut", model::subtract(hex_prism(ms.s, 0, h, true, true), hole), steel()}};
      }};
}

Part washer_part() {
  return {
      "washer",
      "ISO 7089 plain washer, normal series: hole d1, outside d2, from z = 0 to its thickness h",
      {{"size", 8, 3, 24, "", "nominal thread diameter, M3..M24", true}},
      [](const Values& v) {
        const MetricSize& ms = metric_size("washer", v.at("size"));
        const double h = ms.washer_h;
        const Shape s =
            model::subtract(model::cylinder(ms.washer_d2 / 2, h),
                            model::translate(model::cylinder(ms.washer_d1 / 2, h + 2), 0, 0, -1));
        return std::vector<Body>{{"washer", s, steel()}};
      }};
}

}  // namespace

std::span<const MetricSize> metric_sizes() {
  return kSizes;
}

ThreadDiameters thread_diameters(double d, double P, int tolerance_class, bool internal) {
  const ThreadSize t = internal ? internal_thread(d, P, kInternalClasses[tolerance_class], false)
                                : external_thread(d, P, kExternalClasses[tolerance_class], false);
  return {t.major, t.pitch, t.minor};
}

std::vector<Part> fastener_parts() {
  return {hex_bolt_part(), hex_nut_part(), hex_screw_part(), socket_head_cap_screw_part(),
          washer_part()};
}

}  // namespace frep::parts
