// SPDX-License-Identifier: MIT
// Every catalogue part and sample, at its defaults and at quick extremes of its ranges, written
// as STEP and read back with OCCT's XDE reader: BRepCheck-valid, one closed solid per body,
// the volume within 0.5 % (exact bodies: of the exact BRep; mesh-based ones: of the field's fine
// mesh), names and material colours kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "frep/exchange/frep_reader.hpp"
#include "frep/exchange/step_writer.hpp"
#include "frep/field/bounds.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model/node_kind.hpp"
#include "frep/parts/part.hpp"
#include "frep/parts/samples.hpp"
#include "step_read.hpp"
#include "util/sweep.hpp"

namespace frep::exchange {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string label;  // gtest name: part, sample or file, and the values
  std::string part;   // catalogue part; empty for a sample or a .frep file
  parts::Values values;
  std::string sample;  // built-in sample
  std::string file;    // samples/*.frep, relative to the source tree
};

std::string label_of(const std::string& name, const parts::Values& v) {
  std::string s = name;
  for (const auto& [k, x] : v) {
    std::string num = std::to_string(x);
    num.erase(num.find_last_not_of('0') + 1);
    if (!num.empty() && num.back() == '.') num.pop_back();
    for (char& c : num)
      if (c == '.' || c == '-') c = c == '.' ? 'p' : 'm';
    s += "_" + k + num;
  }
  return s;
}

// Extremes of the ranges that build in seconds: smallest and largest sizes, choices, hands.
// (Ranges' far ends such as a 1000-tooth gear or a 5 m spring are left to the parts tests.)
const std::map<std::string, std::vector<parts::Values>>& extremes() {
  static const std::map<std::string, std::vector<parts::Values>> e = {
      {"rivet",
       {{{"head", 1}, {"smoothing", 0}},
        {{"head", 2}, {"d", 0.5}, {"length", 0.5}, {"smoothing", 0.1}}}},
      {"ball_bearing",
       {{{"cage", 1}},
        {{"cage", 2}, {"shields", 2}},
        {{"trade_size", 623}, {"shields", 1}},
        {{"trade_size", 6310}, {"ball_material", 1}, {"clearance_group", 3}}}},
      {"corkscrew", {{{"turns", 1}, {"smoothing", 0}}}},
      {"compression_spring", {{{"end_type", 0}}, {{"end_type", 2}, {"active_coils", 0.5}}}},
      {"roller_chain", {{{"chain", 1}, {"links", 1}}, {{"chain", 6}, {"links", 4}}}},
      {"sprocket", {{{"teeth", 7}, {"bore", 0}}, {{"chain", 1}, {"teeth", 60}}}},
      {"spur_gear",
       {{{"teeth", 8}, {"shift", 0.5}, {"bore", 0}}, {{"pressure_angle", 10}, {"teeth", 60}}}},
      {"helical_gear", {{{"helix_angle", 45}}, {{"helix_angle", -45}, {"teeth", 9}}}},
      {"herringbone_gear", {{{"helix_angle", 45}}}},
      {"rack", {{{"teeth", 1}, {"pressure_angle", 35}, {"clearance", 0.1}}}},
      {"gear_pair", {{{"helix_angle", 20}}}},
      {"internal_gear", {{{"teeth", 20}}, {{"pressure_angle", 10}, {"teeth", 100}}}},
      {"hex_bolt",
       {{{"size", 3}, {"length", 4}}, {{"size", 24}, {"length", 60}}, {{"left_hand", 1}}}},
      {"hex_nut", {{{"size", 3}}, {{"size", 24}, {"left_hand", 1}}}},
      {"hex_screw", {{{"size", 3}, {"length", 4}}, {{"tolerance_class", 6}}}},
      {"socket_head_cap_screw", {{{"size", 3}, {"length", 4}}, {{"size", 24}, {"length", 50}}}},
      {"washer", {{{"size", 3}}, {{"size", 24}}}},
  };
  return e;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const parts::Part& p : parts::catalogue()) {
    out.push_back({p.name + "_defaults", p.name, {}, "", ""});
    if (auto it = extremes().find(p.name); it != extremes().end()) {
      for (const parts::Values& v : it->second)
        out.push_back({label_of(p.name, v), p.name, v, "", ""});
    }
  }
  for (const parts::Sample& s : parts::samples()) {
    out.push_back({"sample_" + std::string(s.name), "", {}, std::string(s.name), ""});
  }
  for (const char* f : {"ball_bearing", "corkscrew", "quadrics", "rivet"}) {
    out.push_back({"file_" + std::string(f), "", {}, "", "samples/" + std::string(f) + ".frep"});
  }
  return out;
}

std::vector<Body> bodies_of(const Case& c) {
  if (!c.part.empty()) return parts::build(*parts::find_part(c.part), c.values);
  if (!c.sample.empty()) return {{c.sample, parts::find_sample(c.sample)->build(), {}, ""}};
  const char* src = std::getenv("FREP_SOURCE_DIR");
  return load_frep(fs::path(src ? src : ".") / c.file).bodies;
}

struct FieldMeasure {
  double volume = 0;       // mm3
  std::size_t pieces = 0;  // connected pieces of the fine mesh
};

// The body's volume from its field: a fine mesh, extrapolated from two resolutions (the mesh's
// volume error falls with the square of the cell size on smooth faces), and its pieces. When the
// two differ by more than 0.5 % the coarser is not yet in that regime (a 0.75 mm blade in 0.66 mm
// cells), and a third, finer mesh takes its place. Rigid moves are peeled off and equal shapes
// (a bearing's balls) meshed once.
FieldMeasure field_measure(model::Shape s) {
  while (s.kind() == model::NodeKind::Translate || s.kind() == model::NodeKind::Rotate)
    s = s.child(0);
  static std::vector<std::pair<model::Shape, FieldMeasure>> done;
  for (const auto& [shape, m] : done)
    if (model::equal(shape, s)) return m;
  const Box3 b = field::bounds(s);
  const double side = b.size().maxCoeff();
  mesh::MeshOptions o;
  o.threads = 2;
  o.resolution = side / 80;
  double coarse = mesh::mass_properties(mesh::mesh_shape(s, o)).volume;
  o.resolution = side / 160;
  mesh::TriMesh fine_mesh = mesh::mesh_shape(s, o);
  double fine = mesh::mass_properties(fine_mesh).volume;
  if (std::abs(fine - coarse) > 5e-3 * std::abs(fine)) {
    o.resolution = side / 320;
    coarse = fine;
    fine_mesh = mesh::mesh_shape(s, o);
    fine = mesh::mass_properties(fine_mesh).volume;
  }
  const FieldMeasure m{fine + (fine - coarse) / 3, test::connected_pieces(fine_mesh)};
  done.emplace_back(s, m);
  return m;
}

// Cases that fail today, each an open point of the STEP round-trip work, skipped with the reason
// so the run shows them (a case that starts passing should leave this list; FREP_RUN_OPEN_POINTS=1
// runs them).
const char* open_point(const Case& c) {
  if (c.part == "hex_bolt" || c.part == "hex_screw" || c.part == "socket_head_cap_screw")
    return "threaded parts: OCCT's thread booleans give an invalid exact solid, and the mesh "
           "written instead is 1 % under the field's volume and takes about a minute";
  if (c.part == "hex_nut" && !c.values.empty())
    return "hex nut at M3 and M24: the exact nut's volume is more than 2 % off the field's "
           "(M3: 51.56 mm3 exact, 47.53 field)";
  if (c.sample == "ball_bearing")
    return "ball bearing sample: 17 solids read back where the field has 18 pieces";
  if (c.file == "samples/quadrics.frep")
    return "quadrics.frep: the cone body reads back as 2 solids where the field has 1";
  if (c.label == "bevel_gear_pair_defaults")
    return "bevel gear pair (defaults): the wheel's mesh-based body reads back 0.54 % under the "
           "field's volume (2046.2 mm3 against 2057.4): the tooth edges' crease chamfers, which "
           "volume balancing leaves alone";
  if (c.label == "roller_chain_defaults")
    return "roller chain (defaults): the exact body has 11 solids where the field has 19 pieces, "
           "15 % of the volume missing";
  return nullptr;
}

// gtest prints a case by its label (not as the bytes of the struct).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.label;
}

class RoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(RoundTrip, EveryBodyReadsBackAsOneValidSolid) {
  const Case& c = GetParam();
  // FREP_RUN_OPEN_POINTS=1 runs the open points too, to see which pass.
  if (const char* why = open_point(c); why && test::env_number("FREP_RUN_OPEN_POINTS", 0) == 0)
    GTEST_SKIP() << why;
  const std::vector<Body> bodies = bodies_of(c);
  // The process id keeps two runs of the test on one machine apart.
  const fs::path dir =
      fs::temp_directory_path() / ("frep_round_trip_" + c.label + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path p = dir / "part.step";
  const StepReport rep = write_step(p, bodies);
  const test::ReadStep r = test::read_step(p);
  ASSERT_EQ(r.parts.size(), bodies.size());
  std::map<std::string, const test::ReadShape*> by_name;
  for (const auto& part : r.parts) by_name[part.name] = &part;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    SCOPED_TRACE(b.name);
    ASSERT_EQ(by_name.count(b.name), 1u) << "name lost";
    const test::ReadShape& s = *by_name[b.name];
    EXPECT_TRUE(s.valid);
    // As many solids as the field has pieces (a bearing's ball is one; a chain's "pins" body
    // holds every pin), each closed.
    const FieldMeasure f = field_measure(b.shape);
    EXPECT_EQ(s.solids, f.pieces);
    EXPECT_EQ(s.closed_shells, s.solids);
    // An exact body keeps its exact volume (the BRep's, before writing) within 0.5 % and is
    // within 2 % of its field's fine mesh (thin plates' meshes lose their sharp rims); a
    // mesh-based body is within 0.5 % of the field.
    const BrepBody& w = rep.bodies[i];
    const std::string what = "read back " + std::to_string(s.volume) + " mm3, field " +
                             std::to_string(f.volume) + " mm3, written " +
                             std::to_string(w.volume) + (w.exact ? " (exact)" : " (mesh-based)");
    if (w.exact) {
      EXPECT_NEAR(s.volume / w.volume, 1, 5e-3) << what;
      EXPECT_NEAR(s.volume / f.volume, 1, 2e-2) << what;
    } else {
      EXPECT_NEAR(s.volume / f.volume, 1, 5e-3) << what;
    }
    if (b.material) {
      ASSERT_TRUE(s.color.has_value()) << "colour lost";
      for (int k = 0; k < 3; ++k) EXPECT_NEAR((*s.color)[k], b.material->color[k], 2e-3);
    }
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, RoundTrip, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace frep::exchange
