// SPDX-License-Identifier: MIT
// The material table: every built-in validates, values are in their physical units, the
// property list drives validation and access.
#include "frep/parts/material.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "frep/error.hpp"

namespace frep::parts {
namespace {

TEST(builtin_materials, HoldsTheTableOfTheIssueAndEachValidates) {
  std::set<std::string> names;
  for (const auto& m : builtin_materials()) {
    names.insert(m.name);
    EXPECT_NO_THROW(validate(m)) << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_EQ(find_material(m.name), &m);
  }
  for (const char* n : {"steel", "stainless_steel", "aluminium_6061", "brass", "bronze", "titanium",
                        "pom", "nylon6", "ptfe", "rubber"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_EQ(find_material("unobtainium"), nullptr);
}

TEST(builtin_materials, ValuesAreInSiUnits) {
  // Catches a table written in g/cm3, MPa or GPa: steel is about 7.85 t/m3 and 210 GPa.
  const Material& steel = *find_material("steel");
  EXPECT_NEAR(steel.density, 7850, 100);
  EXPECT_NEAR(steel.young, 210e9, 10e9);
  EXPECT_NEAR(steel.expansion, 12e-6, 1e-6);
  EXPECT_NEAR(*steel.yield_stress, 235e6, 1e6);
  EXPECT_NEAR(find_material("aluminium_6061")->density, 2700, 50);
  EXPECT_NEAR(find_material("titanium")->density, 4430, 50);
  // Metals are stiffer and denser than polymers, rubber is nearly incompressible and soft.
  for (const char* metal :
       {"steel", "stainless_steel", "aluminium_6061", "brass", "bronze", "titanium"}) {
    EXPECT_GT(find_material(metal)->young, 50e9) << metal;
    EXPECT_TRUE(find_material(metal)->elastoplastic()) << metal;
  }
  for (const char* polymer : {"pom", "nylon6", "ptfe"}) {
    EXPECT_LT(find_material(polymer)->young, 5e9) << polymer;
    EXPECT_LT(find_material(polymer)->density, 2500) << polymer;
  }
  EXPECT_GT(find_material("rubber")->poisson, 0.45);
  EXPECT_LT(find_material("rubber")->young, 0.1e9);
  EXPECT_FALSE(find_material("rubber")->elastoplastic());
}

TEST(material_properties, DriveAccessAndValidation) {
  std::set<std::string> keys;
  for (const auto& p : material_properties()) keys.insert(std::string(p.key));
  EXPECT_EQ(keys, (std::set<std::string>{"density", "young", "poisson", "damping", "expansion",
                                         "yield", "hardening"}));
  Material m = *find_material("pom");
  const MaterialProperty* young = find_material_property("young");
  ASSERT_NE(young, nullptr);
  set_property(m, *young, 3.1e9);
  EXPECT_EQ(m.young, 3.1e9);
  EXPECT_EQ(get_property(m, *young), 3.1e9);
  const MaterialProperty* hardening = find_material_property("hardening");
  EXPECT_FALSE(get_property(m, *hardening).has_value());
  set_property(m, *hardening, 1e8);
  EXPECT_EQ(m.hardening, 1e8);
  EXPECT_EQ(find_material_property("colour"), nullptr);
}

TEST(validate, NamesThePropertyAndItsRange) {
  Material m = *find_material("steel");
  m.poisson = 0.5;
  try {
    validate(m);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
    EXPECT_EQ(e.where(), "poisson");
    EXPECT_STREQ(e.what(),
                 "material steel: poisson = 0.5 is out of range; valid: -1 < poisson < 0.5");
  }
  m = *find_material("steel");
  m.density = -1;
  EXPECT_THROW(validate(m), Error);
  m = *find_material("pom");
  m.yield_stress.reset();
  m.hardening = 1e9;
  EXPECT_THROW(validate(m), Error);
  m = *find_material("pom");
  m.color = {0.5, 1.5, 0};
  try {
    validate(m);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "color green");
  }
}

}  // namespace
}  // namespace frep::parts
