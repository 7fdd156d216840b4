// SPDX-License-Identifier: MIT
// A STEP file from write_step opened by the real FreeCAD (freecadcmd, headless): Part.read
// finds a valid shape with the same solids, volume, box and surface types, and Import.insert
// a one-body file's product name.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "frep/exchange/step_writer.hpp"
#include "frep/model.hpp"
#include "frep/parts/material.hpp"
#include "util/programs.hpp"

namespace frep::exchange {
namespace {

using namespace frep::model;
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

TEST(WriteStep, FreecadReadsTheAssembly) {
  FREP_REQUIRE_PROGRAMS("freecadcmd");
  const char* src = std::getenv("FREP_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const fs::path home =
      fs::temp_directory_path() / ("frep_step_freecad_" + std::to_string(::getpid()));
  fs::remove_all(home);
  fs::create_directories(home);
  const fs::path step = home / "parts.step", result = home / "result.json";

  // A ring with a toroidal groove, 8 balls and a mesh-based blended knob.
  const Shape ring =
      subtract({cylinder(20, 10), cylinder(14, 10), translate(torus(17, 2), 0, 0, 5)});
  const Shape balls = polar_array(translate(sphere(2), 17, 0, 5), 8);
  const Shape knob =
      translate(round_union(cylinder(3, 6), translate(sphere(4), 0, 0, 6), 1), 40, 0, 0);
  const std::vector<Body> bodies = {{"ring", ring, *parts::find_material("steel"), ""},
                                    {"balls", balls, *parts::find_material("brass"), ""},
                                    {"knob", knob, *parts::find_material("pom"), ""}};
  const StepReport rep = write_step(step, bodies);
  const fs::path single = home / "knob.step";
  write_step(single, {bodies[2]});
  double volume = 0;
  for (const auto& b : rep.bodies) volume += b.volume;

  const std::string cmd =
      "cd '" + home.string() + "' && HOME='" + home.string() + "' FREP_STEP_FILE='" +
      step.string() + "' FREP_STEP_SINGLE='" + single.string() + "' FREP_STEP_RESULT='" +
      result.string() + "' timeout 300 freecadcmd '" + src +
      "/tests/step/freecad_read_step.py' > '" + home.string() + "/log.txt' 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << "freecadcmd failed: " << rc;
  ASSERT_TRUE(fs::exists(result)) << "freecadcmd wrote no result";
  std::ifstream in(result);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.at("ok").get<bool>()) << j.value("error", "");
  EXPECT_TRUE(j.at("valid").get<bool>());
  EXPECT_EQ(j.at("solids").get<int>(), 10);
  EXPECT_NEAR(j.at("volume").get<double>(), volume, 1e-6 * volume);
  const double balls_volume = 8 * 4.0 / 3 * kPi * 8;
  EXPECT_NEAR(rep.bodies[1].volume, balls_volume, 1e-3 * balls_volume);
  const auto bb = j.at("bbox");
  // FreeCAD's BoundBox is not tight (control points, tolerances): it holds the parts.
  EXPECT_LE(bb[0].get<double>(), -20 + 1e-6);
  EXPECT_GT(bb[0].get<double>(), -21);
  EXPECT_GE(bb[5].get<double>(), 10 - 0.05);  // the knob's top (6 + 4) and the ring's
  EXPECT_LT(bb[5].get<double>(), 11);
  const auto surfaces = j.at("surfaces").dump();
  EXPECT_NE(surfaces.find("Toroid"), std::string::npos) << surfaces;
  EXPECT_NE(surfaces.find("Sphere"), std::string::npos) << surfaces;
  EXPECT_NE(surfaces.find("Plane"), std::string::npos) << surfaces;
  EXPECT_EQ(j.at("labels").dump(), "[\"knob\"]");
  fs::remove_all(home);
}

}  // namespace
}  // namespace frep::exchange
