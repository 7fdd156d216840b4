// SPDX-License-Identifier: MIT
// `frep export <model> -o out.scad`: the CLI's OpenSCAD route, its options and its refusals.
#include <gtest/gtest.h>

#include "scad_test_util.hpp"

namespace frep::cli {
namespace {

namespace fs = std::filesystem;

std::string frep_cmd(const std::string& args) {
  return std::string("'") + FREP_EXECUTABLE + "' " + args;
}

TEST(ExportScad, WritesALibraryFileWithAModulePerBody) {
  test::ScratchDir dir("cli_scad");
  const fs::path out = dir.path() / "bearing.scad";
  const test::Run r = test::run(frep_cmd("export ball_bearing -o '" + out.string() +
                                         "' --scad-mode native --scad-top-level"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote "), std::string::npos) << r.output;
  const std::string text = test::read_text(out);
  EXPECT_NE(text.find("module frep_"), std::string::npos);
  EXPECT_EQ(text.find("polyhedron(points"), std::string::npos);  // the bearing is all native
  EXPECT_NE(text.find("rotate_extrude"), std::string::npos);     // its grooves are tori
  EXPECT_NE(text.find("mode native"), std::string::npos);        // the header says how it was made
  EXPECT_NE(text.find("--scad-top-level"), std::string::npos);
}

TEST(ExportScad, NativeModeRefusesABlendAndWritesNothing) {
  test::ScratchDir dir("cli_scad");
  const fs::path out = dir.path() / "rivet.scad";
  const test::Run r =
      test::run(frep_cmd("export rivet -o '" + out.string() + "' --scad-mode native"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("round_union"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--scad-mode auto"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(ExportScad, RejectsAnUnknownMode) {
  test::ScratchDir dir("cli_scad");
  const test::Run r = test::run(
      frep_cmd("export rivet -o '" + (dir.path() / "x.scad").string() + "' --scad-mode exact"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'exact'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("native, mesh, auto"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(ExportScad, SanitisesABodyNameAndSaysSo) {
  test::ScratchDir dir("cli_scad");
  const fs::path model = dir.path() / "bad name.frep";
  test::write_text(model,
                   "# a body with a name OpenSCAD cannot take\nexport sphere(2) as \"my ball\"\n");
  const fs::path out = dir.path() / "ball.scad";
  const test::Run r =
      test::run(frep_cmd("export '" + model.string() + "' -o '" + out.string() + "'"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("note: body name 'my ball' is not a valid OpenSCAD identifier"),
            std::string::npos)
      << r.output;
  EXPECT_NE(test::read_text(out).find("module frep_my_ball("), std::string::npos);
}

}  // namespace
}  // namespace frep::cli
