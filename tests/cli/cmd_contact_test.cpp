// SPDX-License-Identifier: MIT
// The parts on the command line: `frep export ball_bearing` into a 3MF of separate bodies,
// `frep contact` of two bodies and of two models, `frep parts --json` and `frep info` of a
// part whose bodies have different materials.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "frep/exchange/mesh_io.hpp"
#include "frep/mesh/mass_properties.hpp"
#include "frep/parts/ball_bearing.hpp"
#include "frep/parts/part.hpp"
#include "util/run_program.hpp"

namespace frep {
namespace {

namespace fs = std::filesystem;

using frep::test::Outcome;
using frep::test::slurp;

class PartsCli : public test::ProgramTest {
 protected:
  PartsCli() : ProgramTest("frep_parts_cli") {}
};

TEST_F(PartsCli, ExportBallBearingTo3mfKeepsEveryBodyApart) {
  const std::string file = path("b.3mf");
  const Outcome r = frep({"export", "ball_bearing", "-p", "trade_size=6204", "-o", file});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<exchange::NamedMesh> objects = exchange::read_objects(file);
  std::set<std::string> names;
  for (const auto& o : objects) names.insert(o.name);
  std::set<std::string> want = {"outer_race", "inner_race"};
  for (int i = 1; i <= 8; ++i) want.insert("ball_" + std::to_string(i));
  EXPECT_EQ(names, want);
  for (const auto& o : objects) {
    const Box3 box = mesh::bounding_box(o.mesh);
    if (o.name == "outer_race") {
      EXPECT_NEAR(box.size().x(), 47, 0.05);
      EXPECT_NEAR(box.size().z(), 14, 0.01);
    } else if (o.name == "inner_race") {
      EXPECT_NEAR(box.lo.z(), 0, 0.01);
    } else {
      EXPECT_NEAR(box.size().x(), 7.9375, 0.05) << o.name;  // the catalogue ball, 5/16 in
    }
  }
}

TEST_F(PartsCli, ContactOfTwoBodiesIsTheGrooveClearance) {
  const Outcome r = frep({"contact", "ball_bearing", "-p", "clearance=0.1", "--body", "ball_3",
                          "--body", "outer_race", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["a"], "ball_bearing:ball_3");
  EXPECT_EQ(j["b"], "ball_bearing:outer_race");
  EXPECT_FALSE(j["interference"].get<bool>());
  EXPECT_NEAR(j["clearance"].get<double>(), 0.1, 1e-5 + j["accuracy"].get<double>());
  const Outcome text =
      frep({"contact", "ball_bearing", "--body", "ball_1", "--body", "inner_race"});
  ASSERT_EQ(text.code, 0) << text.err;
  // By default group CN: ISO 5753-1 gives 5-20 um for 18 < d <= 24, so a ball clears each
  // raceway by a quarter of the middle, 12.5 / 4 um.
  EXPECT_NE(text.out.find("clearance    0.003125 mm"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("normal"), std::string::npos);
  // Meshed to a tolerance the seeds are fewer; the refined value is the same.
  const Outcome adaptive = frep({"contact", "ball_bearing", "--body", "ball_1", "--body",
                                 "inner_race", "--tolerance", "0.02"});
  ASSERT_EQ(adaptive.code, 0) << adaptive.err;
  EXPECT_NE(adaptive.out.find("clearance    0.003125 mm"), std::string::npos) << adaptive.out;
}

TEST_F(PartsCli, ContactOfTwoModelsReportsAnInterference) {
  // A rivet (shank radius 2 at the origin) and a plate it passes through the middle of.
  std::ofstream(path("plate.frep")) << "# a plate (fig. none)\n"
                                    << "export translate(box(10, 10, 2), x = 2.5, z = 5) as "
                                       "\"plate\"\n";
  const Outcome r = frep({"contact", "rivet", "-p", "smoothing=0", path("plate.frep"), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["interference"].get<bool>());
  // The deepest point: the plate's faces meet the shank's axis 2 inside the shank's side.
  EXPECT_NEAR(j["clearance"].get<double>(), -2, 0.05 + j["accuracy"].get<double>());
}

TEST_F(PartsCli, ContactRejectsABodyThatIsNotThere) {
  const Outcome r = frep({"contact", "ball_bearing", "--body", "ball_99", "--body", "inner_race"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--body ball_99: ball_bearing has no such body; valid: outer_race, "
                       "inner_race, ball_1"),
            std::string::npos)
      << r.err;
  const Outcome one = frep({"contact", "ball_bearing", "--body", "ball_1"});
  EXPECT_EQ(one.code, 2);
  EXPECT_NE(one.err.find("contact needs a second solid"), std::string::npos) << one.err;
}

TEST_F(PartsCli, PartsJsonListsEveryPartWithUnitsRangesAndCounts) {
  const Outcome r = frep({"parts", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const parts::Part& p : parts::catalogue()) {
    const nlohmann::json* entry = nullptr;
    for (const auto& e : j["builtin"])
      if (e["name"] == p.name) entry = &e;
    ASSERT_NE(entry, nullptr) << p.name;
    ASSERT_EQ((*entry)["params"].size(), p.params.size()) << p.name;
    for (std::size_t i = 0; i < p.params.size(); ++i) {
      const auto& q = (*entry)["params"][i];
      EXPECT_EQ(q["name"], p.params[i].name);
      EXPECT_EQ(q["unit"], p.params[i].unit);
      EXPECT_EQ(q["integer"].get<bool>(), p.params[i].integer);
      EXPECT_EQ(q["min"].get<double>(), p.params[i].lo);
      EXPECT_EQ(q["max"].get<double>(), p.params[i].hi);
      EXPECT_EQ(q["default"].get<double>(), p.params[i].default_value);
      ASSERT_EQ(q["choices"].size(), p.params[i].choices.size()) << p.name;
      for (std::size_t k = 0; k < p.params[i].choices.size(); ++k) {
        EXPECT_EQ(q["choices"][k]["name"], p.params[i].choices[k]);
        EXPECT_EQ(q["choices"][k]["value"].get<double>(), p.params[i].lo + double(k));
      }
    }
  }
}

// The JSON entry of parameter `param` of the built-in part `part`.
nlohmann::json param_entry(const nlohmann::json& j, const std::string& part,
                           const std::string& param) {
  for (const auto& e : j["builtin"])
    if (e["name"] == part)
      for (const auto& q : e["params"])
        if (q["name"] == param) return q;
  return nullptr;
}

TEST_F(PartsCli, PartsListsTheChoicesOfAnOption) {
  const Outcome r = frep({"parts", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // As the parts document them: cage 0 none, 1 POM, 2 brass; ISO 606 chains 1 05B ... 6 12A.
  EXPECT_EQ(param_entry(j, "ball_bearing", "cage")["choices"],
            nlohmann::json::parse(R"([{"name": "none", "value": 0}, {"name": "pom", "value": 1},
                                      {"name": "brass", "value": 2}])"));
  EXPECT_EQ(param_entry(j, "roller_chain", "chain")["choices"],
            nlohmann::json::parse(R"([{"name": "05B", "value": 1}, {"name": "06B", "value": 2},
                                      {"name": "08B", "value": 3}, {"name": "08A", "value": 4},
                                      {"name": "10A", "value": 5}, {"name": "12A", "value": 6}])"));
  EXPECT_EQ(param_entry(j, "rivet", "d")["choices"], nlohmann::json::array());
  const Outcome text = frep({"parts"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("cage = 0 (none)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("choices: none (0), pom (1), brass (2)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("choices: conical (0), round (1), countersunk (2)"), std::string::npos)
      << text.out;
}

TEST_F(PartsCli, AChoiceIsTakenByNameOrByNumber) {
  const auto info = [this](const std::string& cage) {
    const Outcome r = frep({"info", "ball_bearing", "-p", "trade_size=608", "-p", "cage=" + cage,
                            "--resolution", "0.4", "--json"});
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  };
  const nlohmann::json pom = info("pom"), one = info("1"), none = info("none");
  ASSERT_TRUE(pom.contains("volume") && one.contains("volume") && none.contains("volume"));
  EXPECT_EQ(pom["volume"].get<double>(), one["volume"].get<double>());
  EXPECT_EQ(pom["bodies"].size(), one["bodies"].size());
  // The cage is a body of its own, of POM; without it every body is bearing steel (so info
  // weighs the whole at once) and there is less material.
  std::string cage_material;
  for (const auto& b : pom["bodies"])
    if (b["name"] == "cage") cage_material = b["material"];
  EXPECT_EQ(cage_material, "pom");
  EXPECT_FALSE(none.contains("bodies"));
  EXPECT_EQ(none["material"], "bearing_steel");
  EXPECT_GT(pom["volume"].get<double>(), none["volume"].get<double>());
  const Outcome bad = frep({"info", "ball_bearing", "-p", "cage=steel"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("part ball_bearing: cage = 'steel' is not a choice; valid: none (0), "
                         "pom (1), brass (2)"),
            std::string::npos)
      << bad.err;
  const Outcome range = frep({"info", "ball_bearing", "-p", "cage=3"});
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.err.find("part ball_bearing: cage = 3 is out of range; valid: none (0), pom "
                           "(1), brass (2)"),
            std::string::npos)
      << range.err;
}

TEST_F(PartsCli, InfoWeighsEachBodyWithItsOwnMaterial) {
  const Outcome r = frep({"info", "ball_bearing", "-p", "ball_material=1", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("bodies")) << r.out;
  EXPECT_EQ(j["bodies"].size(), 10u);
  double sum = 0;
  for (const auto& b : j["bodies"]) sum += b["mass"].get<double>();
  EXPECT_NEAR(j["mass"].get<double>(), sum, 1e-9);
  // Eight silicon nitride balls of 5/16 in (the catalogue 6204) and 3200 kg/m3.
  const double ball = 4.0 / 3 * 3.141592653589793 * std::pow(25.4 * 5 / 32, 3) * 3200e-9;
  for (const auto& b : j["bodies"])
    if (b["name"] == "ball_1") {
      EXPECT_NEAR(b["mass"].get<double>(), ball, 0.01 * ball);
    }
  // Symmetric about the axis: the centre of mass on it, mid-width.
  EXPECT_NEAR(j["centroid"][0].get<double>(), 0, 1e-3);
  EXPECT_NEAR(j["centroid"][2].get<double>(), 7, 1e-3);
  // Steel balls instead: heavier.
  const Outcome steel = frep({"info", "ball_bearing", "--json"});
  ASSERT_EQ(steel.code, 0) << steel.err;
  EXPECT_GT(nlohmann::json::parse(steel.out)["mass"].get<double>(), j["mass"].get<double>());
}

}  // namespace
}  // namespace frep
