// SPDX-License-Identifier: MIT
// write_step: files read back with STEPControl_Reader / STEPCAFControl_Reader (solids, names,
// colours, volume, bbox, face types), schemas and units, silence, and no partial files.
#include "frep/exchange/step_writer.hpp"
#include "frep/exchange/step_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "frep/error.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"
#include "frep/parts/material.hpp"
#include "frep/parts/part.hpp"
#include "frep/parts/samples.hpp"
#include "step_read.hpp"

namespace frep::exchange {
namespace {

using namespace frep::model;
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

class StepFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    // The process id too: runs from two build trees at once must not share a folder.
    dir_ = fs::temp_directory_path() /
           ("frep_step_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t files_in_dir() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  static std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

// The bearing of the paper as separate bodies: races and balls with their own materials.
std::vector<Body> bearing_bodies() {
  const double bore = 20, outside = 47, width = 14, ball_r = 3, pitch_r = (bore + outside) / 4;
  const Shape groove = translate(torus(pitch_r, ball_r + 0.2), 0, 0, width / 2);
  const Shape outer =
      subtract({cylinder(outside / 2, width), cylinder(pitch_r + 2, width + 2), groove});
  const Shape inner = subtract({cylinder(pitch_r - 2, width), cylinder(bore / 2, width), groove});
  const Shape balls = polar_array(translate(sphere(ball_r), pitch_r, 0, width / 2), 15);
  parts::Material steel = *parts::find_material("steel");
  parts::Material brass = *parts::find_material("brass");
  return {{"outer_race", outer, steel, ""},
          {"inner_race", inner, steel, ""},
          {"balls", balls, brass, ""}};
}

TEST_F(StepFiles, BearingIsAnAssemblyOfNamedColouredProducts) {
  const fs::path p = dir_ / "bearing.step";
  const auto bodies = bearing_bodies();
  const StepReport rep = write_step(p, bodies);
  EXPECT_EQ(rep.bytes, fs::file_size(p));
  EXPECT_GT(rep.seconds, 0);
  ASSERT_EQ(rep.bodies.size(), 3u);
  for (const auto& b : rep.bodies) {
    EXPECT_TRUE(b.exact) << b.name;
    EXPECT_TRUE(b.brep.empty());
  }
  const test::ReadStep r = test::read_step(p);
  EXPECT_EQ(r.roots, 1u);
  EXPECT_EQ(r.top_name, "bearing");
  EXPECT_EQ(r.plain_solids, 17u);
  ASSERT_EQ(r.parts.size(), 3u);
  std::map<std::string, const test::ReadShape*> by_name;
  for (const auto& part : r.parts) by_name[part.name] = &part;
  ASSERT_EQ(by_name.count("outer_race"), 1u);
  ASSERT_EQ(by_name.count("inner_race"), 1u);
  ASSERT_EQ(by_name.count("balls"), 1u);
  const auto& balls = *by_name["balls"];
  EXPECT_TRUE(balls.valid);
  EXPECT_EQ(balls.solids, 15u);
  EXPECT_NEAR(balls.volume, 15 * 4.0 / 3 * kPi * 27, 1e-3 * 15 * 4.0 / 3 * kPi * 27);
  EXPECT_EQ(balls.face_types.at("sphere"), 15u);
  EXPECT_NEAR(balls.bbox.hi.z(), 10, 1e-3);
  EXPECT_NEAR(balls.bbox.lo.z(), 4, 1e-3);
  for (const char* race : {"outer_race", "inner_race"}) {
    const auto& s = *by_name[race];
    EXPECT_TRUE(s.valid) << race;
    EXPECT_EQ(s.solids, 1u) << race;
    EXPECT_GE(s.face_types.at("torus"), 1u) << race;
    EXPECT_EQ(s.face_types.count("bspline"), 0u) << race;
    EXPECT_LE(s.face_types.at("plane"), 4u) << race;
  }
  EXPECT_NEAR(by_name["outer_race"]->bbox.hi.x(), 23.5, 1e-3);
  EXPECT_NEAR(by_name["inner_race"]->bbox.lo.x(), -14.75, 1e-3);
  // Colours of the materials.
  ASSERT_TRUE(balls.color.has_value());
  const auto brass = parts::find_material("brass")->color;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((*balls.color)[i], brass[i], 1e-3);
  ASSERT_TRUE(by_name["outer_race"]->color.has_value());
  const auto steel = parts::find_material("steel")->color;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((*by_name["outer_race"]->color)[i], steel[i], 1e-3);
}

// Validation properties (CAx-IF: volume, surface area, centroid) on every part; in AP242 the
// materials' names and the balls' placements, which read_step gives back.
TEST_F(StepFiles, Ap242CarriesValidationPropertiesMaterialsAndPlacements) {
  const auto bodies = parts::build(*parts::find_part("ball_bearing"), {});
  StepOptions o;
  o.schema = StepSchema::Ap242;
  const fs::path p = dir_ / "bearing.step";
  write_step(p, bodies, o);
  const std::string text = read_text(p);
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("'geometric validation property','volume'"), bodies.size());
  EXPECT_EQ(count("'geometric validation property','centroid'"), bodies.size());
  EXPECT_EQ(count("REPRESENTATION('surface area'"), bodies.size());
  EXPECT_GE(count("DESCRIPTIVE_REPRESENTATION_ITEM('bearing_steel'"), 1u);
  const std::vector<StepPart> read = read_step(p);
  ASSERT_EQ(read.size(), bodies.size());
  const auto ball =
      std::find_if(read.begin(), read.end(), [](const StepPart& s) { return s.name == "ball_1"; });
  ASSERT_NE(ball, read.end());
  EXPECT_EQ(ball->material, "bearing_steel");
  ASSERT_TRUE(ball->color.has_value());
  // ball_1 sits on +x at the pitch radius, mid-width; its shape is the ball about the origin.
  const Box3 local = test::read_brep(ball->brep).bbox;
  EXPECT_NEAR(local.center().norm(), 0, 1e-6);
  EXPECT_GT(ball->placement[3], 10);
  EXPECT_NEAR(ball->placement[7], 0, 1e-9);
  EXPECT_NEAR(ball->placement[11], 7, 1e-9);  // B / 2 of the 6204
}

TEST_F(StepFiles, SchemaAndMillimetresAreInTheHeader) {
  const std::vector<Body> one = {{"plate", box(10, 20, 3), std::nullopt, ""}};
  write_step(dir_ / "a.step", one);
  const std::string a = read_text(dir_ / "a.step");
  EXPECT_NE(a.find("AUTOMOTIVE_DESIGN"), std::string::npos);  // AP214
  EXPECT_NE(a.find(".MILLI."), std::string::npos);
  EXPECT_NE(a.find("'plate'"), std::string::npos);
  StepOptions o;
  o.schema = parse_step_schema("AP242");
  write_step(dir_ / "b.stp", one, o);
  const std::string b = read_text(dir_ / "b.stp");
  EXPECT_NE(b.find("AP242_MANAGED_MODEL_BASED_3D_ENGINEERING"), std::string::npos);
  EXPECT_EQ(b.find("AUTOMOTIVE_DESIGN"), std::string::npos);
  const auto r = test::read_step(dir_ / "b.stp");
  ASSERT_EQ(r.parts.size(), 1u);
  EXPECT_EQ(r.parts[0].name, "plate");
  EXPECT_NEAR(r.parts[0].volume, 600, 1e-6 * 600);
  EXPECT_NEAR(r.parts[0].bbox.hi.y(), 10, 1e-6);
}

TEST_F(StepFiles, WritingPrintsNothingOnStdout) {
  ::testing::internal::CaptureStdout();
  write_step(dir_ / "q.step", {{"ball", sphere(2), std::nullopt, ""}});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "");
}

TEST_F(StepFiles, MeshBasedBodyReadsBackWithinTheMeshError) {
  const Shape rivet = parts::find_sample("rivet")->build();
  const fs::path p = dir_ / "rivet.step";
  StepOptions o;
  o.brep.mode = BrepMode::Mesh;
  const StepReport rep = write_step(p, {{"rivet", rivet, std::nullopt, ""}}, o);
  ASSERT_EQ(rep.bodies.size(), 1u);
  const BrepBody& b = rep.bodies[0];
  EXPECT_FALSE(b.exact);
  EXPECT_EQ(b.mesh_reason, "mesh mode");
  EXPECT_LE(b.triangles, 20000u);
  const auto r = test::read_step(p);
  ASSERT_EQ(r.parts.size(), 1u);
  EXPECT_TRUE(r.parts[0].valid);
  EXPECT_EQ(r.parts[0].solids, 1u);
  EXPECT_NEAR(r.parts[0].volume, b.volume, 1e-6 * b.volume);
  // The fillet only adds material to shaft + head, and at most a ring of radius 0.5 around
  // the joint circle (r = 2); both bounds widen by the mesh error times the area.
  const double sharp = kPi * 4 * 12 + kPi * 3 / 3 * (16 + 8 + 4);
  const double area = 2 * kPi * 2 * 12 + kPi * (16 + 4) + kPi * (4 + 2) * std::sqrt(9.0 + 4);
  const double slack = area * b.mesh_error;
  EXPECT_GT(r.parts[0].volume, sharp - slack);
  EXPECT_LT(r.parts[0].volume, sharp + 2 * kPi * 2.25 * 0.25 + slack);
  // Sharp rims of a mesh-based body may be chamfered by up to a mesh cell (15/40 mm).
  EXPECT_NEAR(r.parts[0].bbox.hi.z(), 15, 0.375);
  EXPECT_NEAR(r.parts[0].bbox.hi.x(), 4, 0.375);
}

// The screws' threads are cut from the rod and the nut's is fused to its bore: both must reach
// the file (a lost boolean once left a plain rod of the same face count class), so the exact
// solid holds swept faces and weighs what the field's mesh weighs.
TEST_F(StepFiles, FastenersKeepTheirThreads) {
  for (const auto& [name, values] : std::vector<std::pair<std::string, parts::Values>>{
           {"hex_bolt", {{"size", 6}, {"length", 12}}}, {"hex_nut", {{"size", 6}}}}) {
    const Shape s = parts::unite(parts::build(*parts::find_part(name), values));
    const fs::path p = dir_ / (name + ".step");
    const StepReport rep = write_step(p, {{name, s, std::nullopt, ""}});
    ASSERT_EQ(rep.bodies.size(), 1u);
    EXPECT_TRUE(rep.bodies[0].exact) << name;
    const auto r = test::read_step(p);
    ASSERT_EQ(r.parts.size(), 1u);
    EXPECT_TRUE(r.parts[0].valid) << name;
    EXPECT_GT(r.parts[0].face_types.count("bspline"), 0u) << name;
    mesh::MeshOptions o;
    o.resolution = 0.08;
    const double mesh_volume = mesh::mass_properties(mesh::mesh_shape(s, o)).volume;
    EXPECT_NEAR(r.parts[0].volume / mesh_volume, 1, 3e-3) << name;
  }
}

TEST_F(StepFiles, RefusalLeavesNoFileAndKeepsTheOldOne) {
  const fs::path p = dir_ / "handle.step";
  {
    std::ofstream old(p);
    old << "old";
  }
  StepOptions o;
  o.brep.face_budget = 40;
  const Shape handle = parts::find_sample("handle")->build();
  EXPECT_THROW(write_step(p, {{"handle", handle, std::nullopt, ""}}, o), Error);
  EXPECT_EQ(read_text(p), "old");
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary file left
  o.brep.mode = BrepMode::Exact;
  EXPECT_THROW(write_step(dir_ / "new.step", {{"handle", handle, std::nullopt, ""}}, o), Error);
  EXPECT_FALSE(fs::exists(dir_ / "new.step"));
  EXPECT_EQ(files_in_dir(), 1u);
}

// The STEP text `text` with `edit` applied to the first entity line that contains `entity`.
std::string edit_first(std::string text, const std::string& entity,
                       const std::function<void(std::string&)>& edit) {
  const std::size_t at = text.find(entity);
  if (at == std::string::npos) return text;
  const std::size_t begin = text.rfind('\n', at) + 1, end = text.find(';', at);
  std::string line = text.substr(begin, end - begin);
  edit(line);
  return text.replace(begin, end - begin, line);
}

// check_step() is what write_step() runs on its file before renaming it into place. Its fast read
// (a box's planar faces unhealed, a cylinder's curved ones healed) refuses a file that lost a
// face, and one of another volume than written; a face turned inside out, which the healing
// reader mends, fails unhealed and passes Fast by its healing second read.
TEST_F(StepFiles, CheckRefusesWhatDoesNotReadBackValid) {
  for (const auto& [name, shape] : std::vector<std::pair<std::string, Shape>>{
           {"box", box(4, 6, 8)}, {"cylinder", cylinder(2, 5)}}) {
    SCOPED_TRACE(name);
    const fs::path p = dir_ / (name + ".step");
    const StepReport rep = write_step(p, {{name, shape, std::nullopt, ""}});
    ASSERT_EQ(rep.bodies.size(), 1u);
    for (StepReadBack how :
         {StepReadBack::Fast, StepReadBack::PlanarUnhealed, StepReadBack::Healed})
      EXPECT_TRUE(check_step(p, rep.bodies, how).empty());
    const std::string text = read_text(p);
    const auto write = [&](const std::string& t) {
      const fs::path q = dir_ / "edited.step";
      std::ofstream(q) << t;
      return q;
    };

    // One face fewer in the closed shell: open, and short of volume.
    const fs::path open = write(edit_first(text, "CLOSED_SHELL", [](std::string& l) {
      const std::size_t first = l.find("(#", l.find("CLOSED_SHELL"));
      l.erase(first + 1, l.find(',', first) - first);
    }));
    ASSERT_NE(read_text(open), text);
    for (StepReadBack how : {StepReadBack::Fast, StepReadBack::Healed}) {
      const std::vector<std::string> problems = check_step(open, rep.bodies, how);
      ASSERT_EQ(problems.size(), 1u);
      EXPECT_EQ(problems[0].rfind("body '" + name + "' reads back ", 0), 0u) << problems[0];
    }

    // A face turned inside out: the healing reader turns it back, so Fast takes the file (its
    // second read) where the box's unhealed read alone does not.
    const fs::path flipped = write(edit_first(text, "ADVANCED_FACE", [](std::string& l) {
      const std::size_t sense = l.rfind(',') + 1;
      l.replace(sense, 3, l.substr(sense, 3) == ".T." ? ".F." : ".T.");
    }));
    ASSERT_NE(read_text(flipped), text);
    EXPECT_TRUE(check_step(flipped, rep.bodies, StepReadBack::Fast).empty());
    EXPECT_TRUE(check_step(flipped, rep.bodies, StepReadBack::Healed).empty());
    EXPECT_EQ(check_step(flipped, rep.bodies, StepReadBack::PlanarUnhealed).size(),
              name == "box" ? 1u : 0u);
    // The reader's healing is back in place for every other read.
    const auto healed = test::read_step(flipped);
    ASSERT_EQ(healed.parts.size(), 1u);
    EXPECT_TRUE(healed.parts[0].valid);

    // Written as a solid of another volume.
    std::vector<BrepBody> other = rep.bodies;
    other[0].volume *= 1.01;
    const std::vector<std::string> volume = check_step(p, other, StepReadBack::Fast);
    ASSERT_EQ(volume.size(), 1u);
    EXPECT_NE(volume[0].find("volume"), std::string::npos) << volume[0];
    other = rep.bodies;
    other[0].name = "other";
    EXPECT_EQ(check_step(p, other),
              std::vector<std::string>{"body 'other' reads back not found by its name"});
  }
}

TEST_F(StepFiles, BadArgumentsAreOneLineErrors) {
  EXPECT_THROW(write_step(dir_ / "x.step", {}), Error);
  try {
    write_step(dir_ / "no" / "x.step", {{"b", sphere(1), std::nullopt, ""}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find("no folder"), std::string::npos);
  }
  try {
    parse_step_schema("ap203");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("valid: ap214, ap242"), std::string::npos);
  }
  EXPECT_THROW(write_step(dir_ / "h.step", {{"h", half_space(Vec3(0, 0, 1), 0), std::nullopt, ""}}),
               Error);
  EXPECT_EQ(files_in_dir(), 0u);
}

}  // namespace
}  // namespace frep::exchange
