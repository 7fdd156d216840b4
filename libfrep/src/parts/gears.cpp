// SPDX-License-Identifier: MIT
// Part family: involute gears (spur, helical, herringbone, internal, straight bevel, meshing
// pairs), worm and worm wheel, and the rack.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <tuple>

#include "families.hpp"
#include "frep/error.hpp"
#include "frep/model/booleans.hpp"
#include "frep/model/gear.hpp"
#include "frep/model/gear_bevel.hpp"
#include "frep/model/primitives.hpp"
#include "frep/model/sweep.hpp"
#include "frep/model/transforms.hpp"
#include "frep/parts/note.hpp"
#include "part_util.hpp"

namespace frep::parts {
namespace {

using model::Shape;

Material steel() {
  return detail::material("steel");
}

// Runs a model builder, rewording its errors as the part's: "part spur_gear: shift = ...".
template <class F>
auto as_part(const std::string& part, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string msg = e.what();
    const auto colon = msg.find(": ");
    throw Error(e.code(), e.where(),
                "part " + part + ": " + (colon == std::string::npos ? msg : msg.substr(colon + 2)));
  }
}

// --- gears ------------------------------------------------------------------------------------

std::vector<Parameter> gear_parameters(double helix_angle) {
  const model::GearProfile g;
  return {
      {"module", g.module, 0.05, 100, "mm",
       "module m: normal module m_n (ISO 21771), the transverse one m_n / cos β when transverse "
       "= 1; pitch diameter z m_n / cos β"},
      {"teeth", double(g.teeth), 4, 1000, "", "number of teeth z", true},
      {"thickness", 6, 0.1, 10000, "mm", "face width, along the axis z"},
      {"pressure_angle", g.pressure_angle, 10, 35, "deg",
       "pressure angle α: normal α_n (ISO 21771), transverse when transverse = 1"},
      {"helix_angle", helix_angle, -45, 45, "deg",
       "helix angle β at the pitch circle (> 0: right hand; 0: spur)"},
      {"shift", g.shift, -1, 1, "", "profile shift coefficient x (× module)"},
      {"backlash", g.backlash, 0, 10, "mm",
       "backlash, taken off the tooth along the pitch circle (transverse section)"},
      {"clearance", g.clearance, 0, 1, "", "bottom clearance coefficient c (× module)"},
      {"bore", 5, 0, 10000, "mm", "bore diameter (0: none)"},
      {"tip_shortening", 0, 0, 1, "",
       "tip shortening coefficient k (× module): tip diameter less 2 k m, for shifted pairs"},
      {"transverse", 0, 0, 1, "",
       "1: module and pressure_angle are transverse values (frep before ISO 21771); 0: normal",
       true},
  };
}

// A gear's section as the user gives it: module and pressure angle normal (ISO 21771) or
// transverse, shift, clearance, fillet in units of that module.
struct GearSpec {
  double module = 1, pressure_angle = 20, helix_angle = 0;
  int teeth = 20;
  double shift = 0, backlash = 0, clearance = 0.25, tip_shortening = 0, fillet = 0.38;
  bool transverse = false;
};

GearSpec gear_spec(const Values& v) {
  GearSpec g;
  g.module = v.at("module");
  g.teeth = detail::whole(v, "teeth");
  g.pressure_angle = v.at("pressure_angle");
  g.helix_angle = v.at("helix_angle");
  g.shift = v.at("shift");
  g.backlash = v.at("backlash");
  g.clearance = v.at("clearance");
  g.tip_shortening = v.at("tip_shortening");
  g.transverse = v.at("transverse") != 0;
  return g;
}

constexpr double kPi = std::numbers::pi;

double rad(double deg) {
  return deg * kPi / 180;
}

// The transverse section (ISO 21771): m_t = m_n / cos β, tan α_t = tan α_n / cos β.
double transverse_module(const GearSpec& g) {
  return g.transverse ? g.module : g.module / std::cos(rad(g.helix_angle));
}
double transverse_pressure_angle(const GearSpec& g) {
  if (g.transverse) return g.pressure_angle;
  return std::atan(std::tan(rad(g.pressure_angle)) / std::cos(rad(g.helix_angle))) * 180 / kPi;
}

// The transverse GearProfile with the spec's radii: tip r_p + (1 + x − k)·m, root
// r_p − (1 + c − x)·m, tooth thickness m_t·π/2 + 2·x·m·tan α_t − backlash at the pitch circle
// (x·m the same radial shift in both sections), rack tip round ρ = 0.38·m. The profile
// measures shift, clearance and fillet in m_t and always adds one m_t for the tip, so for a
// normal module or a tip shortening its shift is the tip's, and its clearance and backlash
// restore the root and the tooth thickness.
model::GearProfile transverse_profile(const GearSpec& g) {
  model::GearProfile p;
  p.teeth = g.teeth;
  p.module = transverse_module(g);
  p.pressure_angle = transverse_pressure_angle(g);
  if (p.module == g.module && g.tip_shortening == 0) {
    p.shift = g.shift, p.backlash = g.backlash, p.clearance = g.clearance, p.fillet = g.fillet;
    return p;
  }
  const double m = g.module, mt = p.module, ta = std::tan(rad(p.pressure_angle));
  p.shift = (1 + g.shift - g.tip_shortening) * m / mt - 1;
  p.clearance = (1 + g.clearance - g.shift) * m / mt - 1 + p.shift;
  const double s = mt * kPi / 2 + 2 * g.shift * m * ta - g.backlash;
  p.backlash = mt * (kPi / 2 + 2 * p.shift * ta) - s;
  p.fillet = g.fillet * m / mt;
  return p;
}

// The note for teeth the rack undercuts: z_min = 2 cos β / sin²α_t (2 / sin²α for a spur
// gear) and the shift x_min = (z_min − z) / z_min that avoids it.
void note_undercut(const std::string& part, const GearSpec& g, const model::GearDimensions& d) {
  const double st = std::sin(rad(transverse_pressure_angle(g)));
  const double z_min = 2 * (g.module / transverse_module(g)) / (st * st);
  const double x_min = (z_min - g.teeth) / z_min;
  if (!d.undercut && g.shift >= x_min) return;
  note("part " + part + ": teeth = " + std::to_string(g.teeth) +
       " with shift = " + format_number(g.shift) + " are undercut by the ISO 53 rack (z_min = " +
       detail::ceil3(z_min) + " teeth without shift at this pressure angle" +
       (g.helix_angle != 0 ? " and helix angle" : "") + "); a shift >= " + detail::ceil3(x_min) +
       " avoids it");
}

// The gear body (teeth and bore) of a spec, its transverse profile and dimensions.
struct GearBody {
  Shape shape;
  model::GearProfile profile;
  model::GearDimensions dims;
};

GearBody gear_body(const std::string& part, const GearSpec& spec, double t, double bore,
                   bool herringbone) {
  const model::GearProfile profile = transverse_profile(spec);
  const model::GearDimensions dims = as_part(part, [&] { return model::gear_dimensions(profile); });
  note_undercut(part, spec, dims);
  Shape shape = as_part(
      part, [&] { return model::involute_gear(profile, t, spec.helix_angle, herringbone); });
  if (bore > 0) {
    // Keep a wall of one module under the tooth spaces.
    const double max_bore = 2 * dims.root_radius - 2 * spec.module;
    if (!(bore < max_bore))
      detail::reject(part, "bore", bore, "leaves no wall under the teeth",
                     "0 (none) or bore < " + detail::floor3(std::max(max_bore, 0.0)) +
                         " (root diameter - 2 * module)");
    shape = model::subtract(shape, model::translate(model::cylinder(bore / 2, t + 2), 0, 0, -1));
  }
  return {shape, profile, dims};
}

std::vector<Body> make_gear(const std::string& part, const Values& v, bool herringbone) {
  const GearBody g = gear_body(part, gear_spec(v), v.at("thickness"), v.at("bore"), herringbone);
  return {{"gear", g.shape, steel()}};
}

Part gear_part(std::string name, std::string description, double helix_angle, bool herringbone) {
  Part p{name, std::move(description), gear_parameters(helix_angle), {}};
  p.make = [name, herringbone](const Values& v) { return make_gear(name, v, herringbone); };
  return p;
}

// inv α_w = inv α + 2 tan α_n (x1 + x2) / (z1 + z2), solved for α_w (transverse, radians) by
// Newton on inv (its derivative is tan²).
double working_pressure_angle(double alpha_t, double alpha_n, double x_sum, int z_sum) {
  const double target = model::involute(alpha_t) + 2 * std::tan(alpha_n) * x_sum / z_sum;
  double a = alpha_t;
  for (int i = 0; i < 60; ++i) {
    const double t = std::tan(a);
    a = std::clamp(a - (model::involute(a) - target) / (t * t), 1e-3, kPi / 2 - 1e-3);
  }
  return a;
}

Part gear_pair_part() {
  std::vector<Parameter> params = {
      {"teeth1", 18, 4, 1000, "", "pinion teeth z1 (at the origin)", true},
      {"teeth2", 36, 4, 1000, "", "wheel teeth z2 (on +x at the working centre distance)", true},
      {"shift1", 0, -1, 1, "", "pinion profile shift coefficient x1"},
      {"shift2", 0, -1, 1, "", "wheel profile shift coefficient x2"},
      {"bore1", 5, 0, 10000, "mm", "pinion bore diameter (0: none)"},
      {"bore2", 5, 0, 10000, "mm", "wheel bore diameter (0: none)"},
      {"phase", 0, -360, 360, "deg",
       "extra turn of the pinion, counter-clockwise (0: the teeth interleave)"},
  };
  for (Parameter q : gear_parameters(0))
    if (q.name != "teeth" && q.name != "shift" && q.name != "bore") params.push_back(q);
  return {"gear_pair",
          "external spur or helical gear pair, pinion at the origin and wheel on +x at the "
          "working centre distance a_w (ISO 21771), phased so the teeth interleave",
          params, [](const Values& v) {
            GearSpec g1 = gear_spec({{"module", v.at("module")},
                                     {"teeth", v.at("teeth1")},
                                     {"pressure_angle", v.at("pressure_angle")},
                                     {"helix_angle", v.at("helix_angle")},
                                     {"shift", v.at("shift1")},
                                     {"backlash", v.at("backlash") / 2},
                                     {"clearance", v.at("clearance")},
                                     {"tip_shortening", v.at("tip_shortening")},
                                     {"transverse", v.at("transverse")}});
            GearSpec g2 = g1;
            g2.teeth = detail::whole(v, "teeth2");
            g2.shift = v.at("shift2");
            g2.helix_angle = -g1.helix_angle;  // external pair: opposite hands
            const double t = v.at("thickness");
            const GearBody b1 = gear_body("gear_pair", g1, t, v.at("bore1"), false);
            const GearBody b2 = gear_body("gear_pair", g2, t, v.at("bore2"), false);
            const double alpha_t = rad(transverse_pressure_angle(g1));
            const double alpha_n =
                g1.transverse ? std::atan(std::tan(alpha_t) * std::cos(rad(g1.helix_angle)))
                              : rad(g1.pressure_angle);
            const int z_sum = g1.teeth + g2.teeth;
            const double aw_angle =
                working_pressure_angle(alpha_t, alpha_n, g1.shift + g2.shift, z_sum);
            const double aw =
                z_sum * transverse_module(g1) * std::cos(alpha_t) / (2 * std::cos(aw_angle));
            // Tooth 0 of the pinion on the line of centres, a tooth space of the wheel facing it.
            const double phase = v.at("phase");
            const Shape pinion =
                phase != 0 ? model::rotate(b1.shape, Vec3::UnitZ(), phase) : b1.shape;
            const Shape wheel = model::translate(
                model::rotate(b2.shape, Vec3::UnitZ(), 180 + 180.0 / g2.teeth), aw, 0, 0);
            return std::vector<Body>{{"pinion", pinion, steel()}, {"wheel", wheel, steel()}};
          }};
}

// Trochoid interference of a standard pinion (z1) in a standard ring gear (z2) at the centre
// distance a = (z2 − z1) m / 2: the pinion's tip must clear the ring's tooth tips as it leaves
// the mesh, θ1·z1/z2 + inv α_w − inv α_a2 >= θ2 (the gear handbooks' condition, e.g. SDP/SI
// D785 eq. 5-6 to 5-8), with
//   θ1 = acos((r_a2² − r_a1² − a²) / (2 a r_a1)) + inv α_a1 − inv α_w,
//   θ2 = acos((a² + r_a2² − r_a1²) / (2 a r_a2)), cos α_a = r_b / r_a.
bool trochoid_interference(double m, double alpha, int z1, int z2, double ra2) {
  const double a = (z2 - z1) * m / 2, ra1 = m * z1 / 2 + m;
  const double rb1 = m * z1 / 2 * std::cos(alpha), rb2 = m * z2 / 2 * std::cos(alpha);
  const double c1 = (ra2 * ra2 - ra1 * ra1 - a * a) / (2 * a * ra1);
  const double c2 = (a * a + ra2 * ra2 - ra1 * ra1) / (2 * a * ra2);
  if (std::abs(c1) > 1 || std::abs(c2) > 1) return true;  // the tip circles do not cross
  const double inv_a1 = model::involute(std::acos(rb1 / ra1));
  const double inv_a2 = model::involute(std::acos(std::min(1.0, rb2 / ra2)));
  const double th1 = std::acos(c1) + inv_a1 - model::involute(alpha);
  const double th2 = std::acos(c2);
  return th1 * z1 / z2 + model::involute(alpha) - inv_a2 < th2;
}

Part internal_gear_part() {
  std::vector<Parameter> params = {
      {"module", 1, 0.05, 100, "mm", "module m"},
      {"teeth", 40, 20, 1000, "", "number of internal teeth z", true},
      {"thickness", 6, 0.1, 10000, "mm", "face width, along the axis z"},
      {"pressure_angle", 20, 10, 35, "deg", "pressure angle α"},
      {"backlash", 0, 0, 10, "mm", "backlash, taken off the tooth along the pitch circle"},
      {"rim_diameter", 0, 0, 100000, "mm", "outer diameter of the rim (0: root diameter + 6 m)"},
      {"pinion_teeth", 0, 0, 1000, "",
       "teeth of the pinion it meshes with, checked for trochoid interference (0: unchecked)",
       true},
  };
  return {
      "internal_gear",
      "internal (ring) spur gear, axis z, from z = 0 to thickness; tip circle d − 2 m (not "
      "below the base circle), root d + 2.5 m, tooth 0 centred on +x",
      params, [](const Values& v) {
        const char* part = "internal_gear";
        const double m = v.at("module"), t = v.at("thickness"), b = v.at("backlash");
        const int z = detail::whole(v, "teeth");
        const double alpha = rad(v.at("pressure_angle")), ta = std::tan(alpha);
        const double rp = m * z / 2, rb = rp * std::cos(alpha);
        const double ra = std::max(rp - m, rb), rf = rp + 1.25 * m;
        double rim = v.at("rim_diameter") / 2;
        if (rim == 0) rim = rf + 3 * m;
        if (!(rim > rf + 0.5 * m))
          detail::reject(
              part, "rim_diameter", 2 * rim, "leaves no rim under the teeth",
              "0 (automatic) or > " + detail::ceil3(2 * rf + m) + " (root diameter + module)");
        // The tooth spaces are the teeth of an external gear: the same base circle, the
        // internal tooth's space width πm/2 + backlash at the pitch circle, its tip on the
        // ring's root circle; a sharp generating rack just deep enough that the flank is
        // the involute from the ring's tip circle out.
        const double e = kPi * m / 2 + b;
        model::GearProfile space;
        space.module = m;
        space.teeth = z;
        space.pressure_angle = v.at("pressure_angle");
        space.shift = 0.25;
        space.backlash = m * (kPi / 2 + 2 * space.shift * ta) - e;
        space.fillet = 0;
        const double depth =
            std::min(rp * std::pow(std::sin(alpha), 2), 0.9 * (kPi * m / 2 - b) / 2 / ta);
        space.clearance = depth / m - 1 + space.shift;
        const model::GearDimensions d =
            as_part(part, [&] { return model::gear_dimensions(space); });
        if (!(d.form_radius <= ra + 1e-9 * m))
          detail::reject(part, "pressure_angle", v.at("pressure_angle"),
                         "leaves no involute at the tip circle for teeth = " + std::to_string(z),
                         "a smaller pressure angle or more teeth");
        const int z1 = detail::whole(v, "pinion_teeth");
        if (z1 > 0) {
          int z1_max = 0;
          for (int k = 4; k < z; ++k)
            if (!trochoid_interference(m, alpha, k, z, ra)) z1_max = k;
          if (z1 >= z || trochoid_interference(m, alpha, z1, z, ra))
            detail::reject(part, "pinion_teeth", z1,
                           "is too close to teeth = " + std::to_string(z) +
                               ": the pinion's tips would foul the ring's teeth (trochoid "
                               "interference)",
                           z1_max >= 4
                               ? "pinion_teeth <= " + std::to_string(z1_max) +
                                     " (teeth difference >= " + std::to_string(z - z1_max) + ")"
                               : "none for this ring");
        }
        // A space centred on θ = π/z puts the ring's tooth 0 on +x.
        const Shape spaces = model::translate(
            model::rotate(model::involute_gear(space, t + 2), Vec3::UnitZ(), 180.0 / z), 0, 0, -1);
        const Shape ring = model::subtract(
            model::cylinder(rim, t),
            model::unite(model::translate(model::cylinder(ra, t + 2), 0, 0, -1), spaces));
        return std::vector<Body>{{"ring_gear", ring, steel()}};
      }};
}

// --- straight bevel gears ------------------------------------------------------------------

// A bevel gear body: the teeth (model::bevel_gear) less the bore. face_width 0 is automatic:
// min(R_e / 3, 10 m), the usual limits (ISO 23509's guidance, the gear handbooks' b <= R_e/3).
struct BevelBody {
  Shape shape;
  model::BevelGearDimensions dims;
};

BevelBody bevel_body(const std::string& part, model::BevelGear g, double bore,
                     const std::string& bore_name) {
  const double Re = g.module * g.teeth / 2 / std::sin(rad(g.pitch_angle));
  if (g.face_width == 0) g.face_width = std::min(Re / 3, 10 * g.module);
  if (!(g.face_width <= Re / 3 * (1 + 1e-12)))
    detail::reject(part, "face_width", g.face_width,
                   "is over a third of the cone distance R_e = " + detail::floor3(Re) +
                       ": the toe's teeth would be too small to carry load",
                   "0 (automatic) or 0 < face_width <= " + detail::floor3(Re / 3) + " (R_e / 3)");
  const model::BevelGearDimensions d =
      as_part(part, [&] { return model::bevel_gear_dimensions(g); });
  if (d.virtual_teeth < model::undercut_teeth_limit(g.pressure_angle))
    note("part " + part + ": teeth = " + std::to_string(g.teeth) +
         " are undercut by the generating rack (the virtual spur gear has z_v = z / cos δ = " +
         detail::floor3(d.virtual_teeth) + " teeth, below z_min = " +
         detail::ceil3(model::undercut_teeth_limit(g.pressure_angle)) + ")");
  Shape s = as_part(part, [&] { return model::bevel_gear(g); });
  if (bore > 0) {
    // Keep a wall of one module under the toe's root circle.
    const double toe_root =
        d.inner_cone_distance / std::cos(d.dedendum_angle) * std::sin(d.root_angle);
    const double max_bore = 2 * toe_root - 2 * g.module;
    if (!(bore < max_bore))
      detail::reject(part, bore_name, bore, "leaves no wall under the teeth",
                     "0 (none) or " + bore_name + " < " + detail::floor3(std::max(max_bore, 0.0)) +
                         " (the toe's root diameter - 2 * module)");
    s = model::subtract(s, model::translate(model::cylinder(bore / 2, d.height + 2), 0, 0, -1));
  }
  return {s, d};
}

std::vector<Parameter> bevel_common_parameters() {
  const model::BevelGear g;
  return {
      {"module", g.module, 0.05, 100, "mm", "module m at the heel (outer end), ISO 23509 m_et"},
      {"pressure_angle", g.pressure_angle, 10, 35, "deg", "pressure angle α"},
      {"shaft_angle", 90, 10, 170, "deg", "shaft angle Σ between the two gears' axes"},
      {"face_width", 0, 0, 10000, "mm",
       "face width b along the pitch cone, at most R_e / 3 (0: min(R_e / 3, 10 m))"},
      {"backlash", g.backlash, 0, 10, "mm",
       "backlash, taken off the teeth along the heel pitch circle"},
      {"clearance", g.clearance, 0, 1, "", "bottom clearance coefficient c (× module)"},
      enumeration("flank", double(int(g.flank)), {"spherical_involute", "tredgold"},
                  "tooth flank: 0 spherical_involute (exact, meshes conjugately), 1 tredgold "
                  "(the virtual spur gear's involute on the developed back cone)"),
  };
}

model::BevelGear bevel_spec(const Values& v, int teeth, double pitch_angle, double backlash) {
  model::BevelGear g;
  g.module = v.at("module");
  g.teeth = teeth;
  g.pressure_angle = v.at("pressure_angle");
  g.pitch_angle = pitch_angle;
  g.face_width = v.at("face_width");
  g.backlash = backlash;
  g.clearance = v.at("clearance");
  g.flank = v.at("flank") == 1 ? model::BevelFlank::Tredgold : model::BevelFlank::SphericalInvolute;
  return g;
}

Part bevel_gear_part() {
  std::vector<Parameter> params = {
      {"teeth", 20, 4, 1000, "", "number of teeth z", true},
      {"mate_teeth", 20, 4, 1000, "", "teeth of the mating gear, for the pitch cone angle", true},
      {"pitch_angle", 0, 0, 85, "deg",
       "pitch cone angle δ (0: atan(sin Σ / (mate_teeth / teeth + cos Σ)) from mate_teeth and "
       "shaft_angle)"},
      {"bore", 4, 0, 10000, "mm", "bore diameter (0: none)"},
  };
  for (Parameter q : bevel_common_parameters()) params.push_back(q);
  return {"bevel_gear",
          "straight bevel gear (ISO 23509 dimensions, spherical involute teeth), axis z, "
          "flat back on z = 0, apex up, tooth 0 centred on +x",
          params, [](const Values& v) {
            const char* part = "bevel_gear";
            const int z = detail::whole(v, "teeth");
            double delta = v.at("pitch_angle");
            if (delta == 0) {
              delta =
                  model::bevel_pitch_angle(z, detail::whole(v, "mate_teeth"), v.at("shaft_angle"));
              if (!(delta >= 5 && delta <= 85))
                detail::reject(part, "mate_teeth", v.at("mate_teeth"),
                               "gives a pitch cone angle of " + format_number(delta) +
                                   " deg with teeth = " + std::to_string(z) +
                                   " and shaft_angle = " + format_number(v.at("shaft_angle")),
                               "a mate whose pitch cone angle falls in [5, 85] deg");
            } else if (delta < 5) {
              detail::reject(part, "pitch_angle", delta, "is too flat a cone",
                             "0 (from mate_teeth) or [5, 85] deg");
            }
            const BevelBody b =
                bevel_body(part, bevel_spec(v, z, delta, v.at("backlash")), v.at("bore"), "bore");
            return std::vector<Body>{{"gear", b.shape, steel()}};
          }};
}

Part bevel_gear_pair_part() {
  std::vector<Parameter> params = {
      {"teeth1", 16, 4, 1000, "", "pinion teeth z1 (axis z, apex up)", true},
      {"teeth2", 32, 4, 1000, "", "wheel teeth z2 (its axis turned by the shaft angle about y)",
       true},
      {"bore1", 4, 0, 10000, "mm", "pinion bore diameter (0: none)"},
      {"bore2", 4, 0, 10000, "mm", "wheel bore diameter (0: none)"},
      {"phase", 0, -360, 360, "deg",
       "extra turn of the pinion about its axis, counter-clockwise (0: the teeth interleave)"},
  };
  for (Parameter q : bevel_common_parameters()) params.push_back(q);
  return {
      "bevel_gear_pair",
      "straight bevel gear pair with a common apex: pinion about z (back on z = 0), wheel "
      "about the axis at the shaft angle in the xz-plane, phased so the teeth interleave",
      params, [](const Values& v) {
        const char* part = "bevel_gear_pair";
        const int z1 = detail::whole(v, "teeth1"), z2 = detail::whole(v, "teeth2");
        const double sigma = v.at("shaft_angle");
        const double d1 = model::bevel_pitch_angle(z1, z2, sigma), d2 = sigma - d1;
        for (auto [name, z, d] : {std::tuple{"teeth1", z1, d1}, std::tuple{"teeth2", z2, d2}})
          if (!(d >= 5 && d <= 85))
            detail::reject(part, name, z,
                           "gives a pitch cone angle of " + format_number(d) +
                               " deg at shaft_angle = " + format_number(sigma),
                           "tooth counts whose pitch cone angles fall in [5, 85] deg");
        const double half = v.at("backlash") / 2;
        const BevelBody p = bevel_body(part, bevel_spec(v, z1, d1, half), v.at("bore1"), "bore1");
        const BevelBody w = bevel_body(part, bevel_spec(v, z2, d2, half), v.at("bore2"), "bore2");
        // Both apexes on the pinion's, the pitch cones touching along the line in the
        // xz-plane on +x: the pinion's tooth 0 centred on it, a wheel's tooth space facing it
        // (the wheel's local −x turns onto that line).
        const double phase = v.at("phase");
        const Shape pinion = phase != 0 ? model::rotate(p.shape, Vec3::UnitZ(), phase) : p.shape;
        Shape wheel = model::rotate(w.shape, Vec3::UnitZ(), 180 + 180.0 / z2);
        wheel = model::translate(wheel, 0, 0, -w.dims.apex_height);
        wheel = model::rotate(wheel, Vec3::UnitY(), -sigma);
        wheel = model::translate(wheel, 0, 0, p.dims.apex_height);
        return std::vector<Body>{{"pinion", pinion, steel()}, {"wheel", wheel, steel()}};
      }};
}

// --- worm and worm wheel --------------------------------------------------------------------

// DIN 3975 / ISO/TR 10828 cylindrical worm gearing, by the axial module m (= the wheel's
// transverse module): reference diameter d1 = q m, tip d_a1 = d1 + 2 m, root d_f1 = d1 − 2 h_f,
// h_f = (1 + c) m, axial pitch p_x = π m, lead p_z = z1 p_x, lead angle γ = atan(z1 / q);
// wheel d2 = z2 m, centre distance a = (d1 + d2) / 2, throat d_a2 = d2 + 2 m, the throat's
// radius about the worm's axis r_t = a − d_a2 / 2 = d1 / 2 − m.
struct WormSpec {
  double module = 1, q = 10, pressure_angle = 20, clearance = 0.2;
  int starts = 1;
  double lead_angle() const { return std::atan(starts / q); }
};

WormSpec worm_spec(const Values& v) {
  WormSpec w;
  w.module = v.at("module");
  w.q = v.at("diameter_quotient");
  w.pressure_angle = v.at("pressure_angle");
  w.clearance = v.at("clearance");
  w.starts = detail::whole(v, "starts");
  return w;
}

std::vector<Parameter> worm_common_parameters() {
  return {
      {"module", 1, 0.1, 100, "mm", "axial module m_x of the worm (the wheel's transverse module)"},
      {"starts", 1, 1, 8, "", "number of threads (starts) z1 of the worm", true},
      {"diameter_quotient", 10, 5, 30, "", "diameter quotient q = d1 / m_x"},
      {"pressure_angle", 20, 10, 30, "deg",
       "axial pressure angle α_x (ZA worm: straight flanks in the axial section)"},
      {"clearance", 0.2, 0, 1, "", "bottom clearance coefficient c (× module; DIN 3975: 0.2)"},
  };
}

Part worm_part() {
  std::vector<Parameter> params = worm_common_parameters();
  params.push_back({"length", 20, 0.5, 10000, "mm", "threaded length, along the axis z"});
  params.push_back({"bore", 0, 0, 10000, "mm", "bore diameter (0: none)"});
  return {
      "worm",
      "cylindrical worm (DIN 3975, ZA: straight axial flanks), right hand, axis z from z = 0 to "
      "length",
      params, [](const Values& v) {
        const char* part = "worm";
        const WormSpec w = worm_spec(v);
        const double m = w.module, L = v.at("length"), px = kPi * m, lead = w.starts * px;
        const double r1 = w.q * m / 2, ra = r1 + m, rf = r1 - (1 + w.clearance) * m;
        const double ta = std::tan(rad(w.pressure_angle));
        // The axial section of one thread: |z| <= p_x/4 + (r1 − x) tan α_x from a little
        // inside the core to the tip, narrower than the lead so that windings do not touch.
        const double r_in = rf - 0.25 * m;
        const double root_half = px / 4 + (r1 - r_in) * ta;
        if (!(root_half < px / 2))
          detail::reject(part, "pressure_angle", w.pressure_angle,
                         "makes the threads meet below the root", "a smaller pressure angle");
        const Shape section = model::intersect(
            {model::translate(model::box(ra - r_in, 1, 2 * root_half), (ra + r_in) / 2, 0, 0),
             model::half_space(Vec3(ta, 0, 1), px / 4 + r1 * ta),
             model::half_space(Vec3(ta, 0, -1), px / 4 + r1 * ta)});
        const double turns = std::ceil(L / lead) + 2;
        const Shape helix =
            model::translate(model::helical_sweep(section, lead, turns), 0, 0, -lead);
        std::vector<Shape> threads;
        for (int k = 0; k < w.starts; ++k)
          threads.push_back(k == 0 ? helix
                                   : model::rotate(helix, Vec3::UnitZ(), 360.0 * k / w.starts));
        Shape worm =
            model::unite(model::intersect(model::unite(threads), model::cylinder(ra + m, L)),
                         model::cylinder(rf, L));
        const double bore = v.at("bore");
        if (bore > 0) {
          if (!(bore < 2 * rf - 2 * m))
            detail::reject(part, "bore", bore, "leaves no wall under the threads",
                           "0 (none) or bore < " + detail::floor3(std::max(2 * rf - 2 * m, 0.0)) +
                               " (root diameter - 2 * module)");
          worm =
              model::subtract(worm, model::translate(model::cylinder(bore / 2, L + 2), 0, 0, -1));
        }
        return std::vector<Body>{{"worm", worm, steel()}};
      }};
}

// True when the teeth of `g` keep a land of at least `land` (mm) on their tip circle.
bool keeps_tip_land(const GearSpec& g, double land) {
  try {
    const model::GearDimensions d = model::gear_dimensions(transverse_profile(g));
    return 2 * d.tip_radius * model::flank_half_angle(d, d.tip_radius) >= land;
  } catch (const Error&) {
    return false;
  }
}

Part worm_wheel_part() {
  std::vector<Parameter> params = worm_common_parameters();
  params.insert(params.begin() + 1,
                {"teeth", 30, 10, 1000, "", "number of teeth z2 of the wheel", true});
  params.push_back({"face_width", 0, 0, 10000, "mm",
                    "face width b2 along z (0: 2 m sqrt(q + 1), the usual rule)"});
  params.push_back({"bore", 5, 0, 10000, "mm", "bore diameter (0: none)"});
  return {"worm_wheel",
          "throated worm wheel (DIN 3975) for the worm of the same module, starts and q: axis z, "
          "from z = 0 to face_width, the worm's axis along y at x = a, z = face_width / 2",
          params, [](const Values& v) {
            const char* part = "worm_wheel";
            const WormSpec w = worm_spec(v);
            const double m = w.module;
            const int z2 = detail::whole(v, "teeth");
            double b2 = v.at("face_width");
            if (b2 == 0) b2 = 2 * m * std::sqrt(w.q + 1);
            const double r1 = w.q * m / 2, r2 = z2 * m / 2, a = r1 + r2, rt = r1 - m;
            // The teeth: a helical gear of the transverse module m and pressure angle α_x with
            // the helix angle γ (the worm's lead angle, same hand), its tip half a module above the
            // throat, cut by the throat: the torus about the worm's axis of radius r_t.
            GearSpec g;
            g.module = m;
            g.teeth = z2;
            g.pressure_angle = w.pressure_angle;
            g.helix_angle = w.lead_angle() * 180 / kPi;
            g.clearance = w.clearance;
            g.transverse = true;
            // On wheels of few teeth (below 18 at 20 deg) that tip comes to a point: it is lowered
            // towards the throat in steps of 0.05 m to the first that keeps a tip land of 0.01 m,
            // and down to the throat (no throat cut left) when none does.
            g.tip_shortening = -0.5;
            while (g.tip_shortening < -0.05 + 1e-9 && !keeps_tip_land(g, 0.01 * m))
              g.tip_shortening += 0.05;
            g.tip_shortening = std::round(g.tip_shortening * 20) / 20;
            if (g.tip_shortening != -0.5)
              note("part " + std::string(part) + ": teeth = " + std::to_string(z2) +
                   " would come to a point on the tip circle half a module above the throat; the "
                   "tip is " +
                   format_number(-g.tip_shortening) + " module above the throat instead");
            const GearBody body = gear_body(part, g, b2, v.at("bore"), false);
            const Shape wheel =
                g.tip_shortening == 0
                    ? body.shape
                    : model::subtract(body.shape,
                                      model::translate(model::torus(a, rt), 0, 0, b2 / 2));
            return std::vector<Body>{{"wheel", wheel, steel()}};
          }};
}

Part rack_part() {
  const model::RackProfile r;
  return {"rack",
          "straight involute rack along +x, teeth up (+y), back on y = 0",
          {
              {"module", r.module, 0.05, 100, "mm", "module m: tooth spacing / π"},
              {"teeth", double(r.teeth), 1, 10000, "", "number of teeth (length = teeth · π · m)",
               true},
              {"thickness", 6, 0.1, 10000, "mm", "face width, along z"},
              {"height", r.height, 0.1, 10000, "mm", "from the back to the pitch line"},
              {"pressure_angle", r.pressure_angle, 10, 35, "deg", "pressure angle α"},
              {"backlash", r.backlash, 0, 10, "mm", "backlash, taken off the tooth"},
              {"clearance", r.clearance, 0, 1, "", "bottom clearance coefficient c (× module)"},
          },
          [](const Values& v) {
            model::RackProfile p;
            p.module = v.at("module");
            p.teeth = detail::whole(v, "teeth");
            p.height = v.at("height");
            p.pressure_angle = v.at("pressure_angle");
            p.backlash = v.at("backlash");
            p.clearance = v.at("clearance");
            const Shape s = as_part("rack", [&] { return model::rack(p, v.at("thickness")); });
            return std::vector<Body>{{"rack", s, steel()}};
          }};
}

}  // namespace

std::vector<Part> gear_parts() {
  return {
      gear_part("spur_gear", "external involute spur gear, axis z, from z = 0 to thickness", 0,
                false),
      gear_part("helical_gear", "external involute helical gear (β > 0: right hand)", 15, false),
      gear_part("herringbone_gear", "external involute double-helical (herringbone) gear", 15,
                true),
      rack_part(),
      gear_pair_part(),
      internal_gear_part(),
      bevel_gear_part(),
      bevel_gear_pair_part(),
      worm_part(),
      worm_wheel_part(),
  };
}

}  // namespace frep::parts
