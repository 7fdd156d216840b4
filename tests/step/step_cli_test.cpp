// SPDX-License-Identifier: MIT
// `frep export ... -o x.step`: the real program writes a STEP file, says which bodies are
// mesh-based, and refuses bad input with one line and no file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "step_read.hpp"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run_frep(const std::string& args) {
  const fs::path dir = fs::temp_directory_path();
  const fs::path out = dir / "frep_step_cli_out.txt", err = dir / "frep_step_cli_err.txt";
  const std::string cmd = std::string(FREP_EXECUTABLE) + " " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

class StepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "frep_step_cli";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(StepCli, ExportsAnExactBearing) {
  const fs::path p = dir_ / "bearing.stp";
  const CliRun r = run_frep("export ball_bearing -o '" + p.string() + "' --step-schema ap242");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ap242"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("mesh-based"), std::string::npos) << r.err;
  const auto f = frep::test::read_step(p);
  EXPECT_GE(f.parts.size(), 3u);  // races and balls
  std::size_t solids = 0;
  for (const auto& part : f.parts) {
    EXPECT_TRUE(part.valid) << part.name;
    EXPECT_EQ(part.face_types.count("bspline"), 0u) << part.name;
    solids += part.solids;
  }
  EXPECT_EQ(f.plain_solids, solids);
  EXPECT_GT(solids, 5u);
}

TEST_F(StepCli, SaysWhichBodiesAreMeshBased) {
  const fs::path p = dir_ / "handle.step";
  const CliRun r = run_frep("export handle -o '" + p.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("is mesh-based (implicit)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("1 mesh-based"), std::string::npos) << r.out;
  const auto f = frep::test::read_step(p);
  ASSERT_EQ(f.parts.size(), 1u);
  EXPECT_TRUE(f.parts[0].valid);
}

TEST_F(StepCli, ExactModeRefusesAFormula) {
  const fs::path p = dir_ / "handle.step";
  const CliRun r = run_frep("export handle -o '" + p.string() + "' --step-mode exact");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("'implicit' has no exact lowering"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(StepCli, RefusesAMeshOverTheBudget) {
  const fs::path p = dir_ / "cork.step";
  const CliRun r = run_frep("export corkscrew -o '" + p.string() + "' --face-budget 100");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("face budget of 100"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--face-budget"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(StepCli, BadOptionValuesAreUsageErrors) {
  const fs::path p = dir_ / "x.step";
  CliRun r = run_frep("export rivet -o '" + p.string() + "' --step-schema ap203");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("valid: ap214, ap242"), std::string::npos) << r.err;
  r = run_frep("export rivet -o '" + p.string() + "' --face-budget 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--face-budget = 0"), std::string::npos) << r.err;
  r = run_frep("export rivet -o '" + p.string() + "' --step-mode fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("valid: exact, mesh, auto"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
