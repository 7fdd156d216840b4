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
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "frep/exchange/frep_reader.hpp"
#include "frep/exchange/step_writer.hpp"
#include "frep/field/bounds.hpp"
#include "frep/field/point_eval.hpp"
#include "frep/field/tape.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model/node_kind.hpp"
#include "frep/model/patterns.hpp"
#include "frep/model/transforms.hpp"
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
      {"bevel_gear", {{{"flank", 1}, {"teeth", 4}, {"pitch_angle", 20}, {"bore", 0}}}},
      {"bevel_gear_pair", {{{"shaft_angle", 150}, {"teeth1", 20}, {"teeth2", 20}}}},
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

// One shape's fine mesh, measured: as FieldMeasure, plus the mesh and its cell for the checks
// of measure_apart().
struct Meshed {
  FieldMeasure m;
  mesh::TriMesh mesh;
  double cell = 0;  // mm
};

using MeshCache = std::vector<std::pair<model::Shape, std::unique_ptr<Meshed>>>;

// The shape's volume from its field: a fine mesh, extrapolated from two resolutions (the mesh's
// volume error falls with the square of the cell size on smooth faces), and its pieces. When the
// two differ by more than 0.5 % the coarser is not yet in that regime (a 0.75 mm blade in 0.66 mm
// cells), and a third, finer mesh takes its place. Equal shapes (a bearing's balls, a chain's
// bushings) are meshed once per `done`.
const Meshed& mesh_measure(const model::Shape& s, MeshCache& done) {
  for (const auto& [shape, m] : done)
    if (model::equal(shape, s)) return *m;
  const Box3 b = field::bounds(s);
  const double side = b.size().maxCoeff();
  mesh::MeshOptions o;
  o.threads = 2;
  o.resolution = side / 80;
  double coarse = mesh::mass_properties(mesh::mesh_shape(s, o)).volume;
  o.resolution = side / 160;
  auto m = std::make_unique<Meshed>();
  m->mesh = mesh::mesh_shape(s, o);
  m->cell = o.resolution;
  double fine = mesh::mass_properties(m->mesh).volume;
  if (std::abs(fine - coarse) > 5e-3 * std::abs(fine)) {
    o.resolution = side / 320;
    coarse = fine;
    m->mesh = mesh::mesh_shape(s, o);
    m->cell = o.resolution;
    fine = mesh::mass_properties(m->mesh).volume;
  }
  m->m = {fine + (fine - coarse) / 3, test::connected_pieces(m->mesh)};
  done.emplace_back(s, std::move(m));
  return *done.back().second;
}

// An operand of a union or a copy of an array's child, with the rigid map placing it.
struct Placed {
  model::Shape shape;
  Mat4 place;
};

// `s` under `place` as the operands of its unions and the copies of its arrays (rigid moves
// peeled off into the placement), down to the first node that is neither.
void placed_leaves(const model::Shape& s, const Mat4& place, std::vector<Placed>& out) {
  using model::NodeKind;
  switch (s.kind()) {
    case NodeKind::Translate:
    case NodeKind::Rotate:
      placed_leaves(s.child(0), place * model::transform_matrix(s), out);
      return;
    case NodeKind::Union:
    case NodeKind::RUnion:
      for (const model::Shape& c : s.children()) placed_leaves(c, place, out);
      return;
    case NodeKind::LinearArray:
    case NodeKind::PolarArray:
      for (int k = 0; k < int(s.param("n")); ++k) {
        Mat4 m = Mat4::Identity();
        if (s.kind() == NodeKind::LinearArray) {
          m.topRightCorner<3, 1>() = k * Vec3(s.param("dx"), s.param("dy"), s.param("dz"));
        } else {
          const double a = k * model::polar_step_deg(s) * 3.14159265358979323846 / 180;
          m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
        }
        placed_leaves(s.child(0), place * m, out);
      }
      return;
    default:
      out.push_back({s, place});
  }
}

// The pieces the inside {F < 0} of a leaf has where its mesh cannot tell: a double cone (a
// quadric λ(x² + y²) − μz², clipped by operands that reach both nappes) is two pieces meeting
// only at the apex, where F = 0, and its mesh joins them through a neck of its cell size.
std::size_t leaf_pieces(const model::Shape& s, const Meshed& m) {
  if (s.kind() != model::NodeKind::Intersection) return m.m.pieces;
  for (const model::Shape& c : s.children()) {
    if (c.kind() != model::NodeKind::Quadric) continue;
    const auto q = c.params();  // A B C D E F G H J K
    const bool double_cone = q[0] > 0 && q[1] > 0 && q[2] < 0 && q[3] == 0 && q[4] == 0 &&
                             q[5] == 0 && q[6] == 0 && q[7] == 0 && q[8] == 0 && q[9] == 0;
    const Box3 b = field::bounds(s);
    if (double_cone && m.m.pieces == 1 && b.lo.z() < 0 && b.hi.z() > 0 && b.contains(Vec3::Zero()))
      return 2;
  }
  return m.m.pieces;
}

// The measure of a body whose leaves (placed_leaves) keep apart: each leaf meshed at its own
// size, the volumes and pieces added. Apart means that no vertex of either leaf's mesh, nor any
// point a step of the finer of their cells from it along an axis, is inside the other leaf
// (F < 0): two leaves that touch or overlap have vertices of the finer mesh on or in each
// other. (Only the sign is read: a difference's field can be 0 far from its solid, on a face
// the subtracted solid shares with it.) Nullopt when some two are not apart: the body is then
// measured whole.
std::optional<FieldMeasure> measure_apart(const std::vector<Placed>& leaves) {
  MeshCache cache;
  std::vector<const Meshed*> meshed;
  std::vector<Box3> boxes;  // of each placed leaf's mesh
  for (const Placed& l : leaves) {
    meshed.push_back(&mesh_measure(l.shape, cache));
    Box3 b = Box3::empty();
    for (const Vec3& v : meshed.back()->mesh.vertices) {
      const Vec3 w = (l.place * v.homogeneous()).head<3>();
      b = b.united({w, w});
    }
    boxes.push_back(b);
  }
  std::vector<std::shared_ptr<field::PointEvaluator>> fields(leaves.size());
  const auto outside = [&](std::size_t i, std::size_t j, double gap) {
    // No vertex of leaf i, nor a point `gap` from it along an axis, inside leaf j.
    if (!fields[j]) {
      for (std::size_t k = 0; k < j; ++k)
        if (model::equal(leaves[k].shape, leaves[j].shape) && fields[k]) fields[j] = fields[k];
      if (!fields[j])
        fields[j] = std::make_shared<field::PointEvaluator>(field::compile(leaves[j].shape));
    }
    const Mat4 to_j = leaves[j].place.inverse() * leaves[i].place;
    const Box3 near = boxes[j].expanded(2 * gap);
    for (const Vec3& v : meshed[i]->mesh.vertices) {
      const Vec3 w = (leaves[i].place * v.homogeneous()).head<3>();
      if (!near.contains(w)) continue;
      const Vec3 u = (to_j * v.homogeneous()).head<3>();
      for (int k = 0; k < 7; ++k) {
        Vec3 d = Vec3::Zero();
        if (k > 0) d[(k - 1) / 2] = k % 2 ? gap : -gap;
        if (fields[j]->eval(u + to_j.topLeftCorner<3, 3>() * d) < 0) return false;
      }
    }
    return true;
  };
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    for (std::size_t j = i + 1; j < leaves.size(); ++j) {
      const double gap = std::min(meshed[i]->cell, meshed[j]->cell);
      if (boxes[i].expanded(2 * gap).intersected(boxes[j]).is_empty()) continue;
      if (!outside(i, j, gap) || !outside(j, i, gap)) return std::nullopt;
    }
  }
  FieldMeasure f;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    f.volume += meshed[i]->m.volume;
    f.pieces += leaf_pieces(leaves[i].shape, *meshed[i]);
  }
  return f;
}

// The body's volume and pieces from its field (mesh_measure). A union or array whose operands
// keep apart is measured operand by operand, each meshed finely at its own size: the whole
// body's cell (1/160 of a chain's length, 0.9 mm) would close up a bushing's 0.9 mm wall, and a
// bearing's 0.29 mm its balls' 0.2 mm clearance.
FieldMeasure field_measure(const model::Shape& s) {
  std::vector<Placed> leaves;
  placed_leaves(s, Mat4::Identity(), leaves);
  const model::Shape key = leaves.size() == 1 ? leaves[0].shape : s;
  static std::vector<std::pair<model::Shape, FieldMeasure>> done;  // a bearing's equal balls
  for (const auto& [shape, m] : done)
    if (model::equal(shape, key)) return m;
  std::optional<FieldMeasure> f;
  if (leaves.size() > 1) f = measure_apart(leaves);
  if (!f) {
    MeshCache cache;
    const Meshed& m = mesh_measure(key, cache);
    f = FieldMeasure{m.m.volume, leaves.size() == 1 ? leaf_pieces(key, m) : m.m.pieces};
  }
  done.emplace_back(key, *f);
  return *f;
}

// Cases that fail today, each an open point of the STEP round-trip work, skipped with the reason
// so the run shows them (a case that starts passing should leave this list; FREP_RUN_OPEN_POINTS=1
// runs them).
const char* open_point([[maybe_unused]] const Case& c) {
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
  // write_step() read its file back without healing shapes of planar faces: a healing reader
  // (every shape healed, what FreeCAD does) finds the same.
  EXPECT_EQ(check_step(p, rep.bodies, StepReadBack::Healed), std::vector<std::string>{});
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
