// SPDX-License-Identifier: MIT
// Part compression_spring: free length, coil count along a line, wire volume (a meridional
// circle swept about the axis: Pappus), valid meshes, and a wire too thick for its pitch.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "util/mesh_checks.hpp"
#include "util/parts.hpp"

namespace frep::parts {
namespace {

using test::build_part;
constexpr double kPi = std::numbers::pi;

model::Shape spring(const Values& v) {
  const auto b = build_part("compression_spring", v);
  EXPECT_EQ(b.size(), 1u);
  EXPECT_EQ(b.front().name, "spring");
  return b.front().shape;
}

// Coils met by a vertical line through the wire's centre circle at 90° from the start.
int coils(const model::Shape& s, double mean_diameter, double length) {
  test::Probe f(s);
  return f.crossings(Vec3(0, mean_diameter / 2, -1), Vec3(0, mean_diameter / 2, length + 1), 0.01);
}

TEST(compression_spring, FreeLengthOutsideDiameterAndCoilCount) {
  for (int ends : {0, 1, 2}) {
    SCOPED_TRACE(ends);
    const model::Shape s = spring({{"end_type", ends}});
    const Box3 box = mesh::bounding_box(test::mesh_of(s, 0.08));
    EXPECT_NEAR(box.lo.z(), 0, 0.03);
    EXPECT_NEAR(box.hi.z(), 30, 0.03);
    EXPECT_NEAR(box.hi.x(), (12 + 1.6) / 2, 0.03);
    // Six active coils, plus one dead coil at each closed end.
    EXPECT_EQ(coils(s, 12, 30), ends == 0 ? 6 : 8);
  }
  EXPECT_EQ(coils(spring({{"active_coils", 9}, {"end_type", 0}, {"free_length", 40}}), 12, 40), 9);
}

TEST(compression_spring, WireVolumeIsTheSweptCircle) {
  // Sweeping a circle of the axial plane about the axis: V = (π d² / 4) (π D) × turns.
  const double d = 1.6, D = 12;
  for (int ends : {0, 1}) {
    const double turns = 6 + (ends == 0 ? 0 : 2);
    const double want = kPi * d * d / 4 * kPi * D * turns;
    const double got =
        mesh::mass_properties(test::mesh_of(spring({{"end_type", ends}}), 0.08)).volume;
    EXPECT_NEAR(got, want, 0.01 * want) << ends;
  }
  // Grinding removes wire at both ends.
  const double closed =
      mesh::mass_properties(test::mesh_of(spring({{"end_type", 1}}), 0.08)).volume;
  const double ground =
      mesh::mass_properties(test::mesh_of(spring({{"end_type", 2}}), 0.08)).volume;
  EXPECT_LT(ground, closed);
}

TEST(compression_spring, MeshesIntoAValidSolid) {
  for (int ends : {0, 1, 2}) {
    SCOPED_TRACE(ends);
    EXPECT_TRUE(test::is_valid_solid(test::mesh_of(spring({{"end_type", ends}}))));
  }
  // Fractional coils turn the last sections by the remaining angle.
  EXPECT_TRUE(test::is_valid_solid(test::mesh_of(spring({{"active_coils", 5.5}}))));
}

TEST(compression_spring, RejectsAWireThickerThanThePitch) {
  // Closed ends: d <= L / (1.05 n + 3.1) = 30 / 9.4.
  const std::string m = test::rejection([] {
    build_part("compression_spring", {{"wire_diameter", 3.5}});
  });
  EXPECT_EQ(m.substr(0, m.find('|')), "wire_diameter");
  EXPECT_NE(m.find("compression_spring: wire_diameter = 3.5 is too thick for the pitch"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("valid: wire_diameter <= free_length / (1.05 active_coils + 3.1) = 3.191"),
            std::string::npos)
      << m;
  EXPECT_EQ(test::rejection([] {
              build_part("compression_spring", {{"wire_diameter", 3.19}, {"mean_diameter", 20}});
            }),
            "no error");
  const std::string tight = test::rejection([] {
    build_part("compression_spring", {{"wire_diameter", 2}, {"mean_diameter", 3}});
  });
  EXPECT_NE(tight.find("mean_diameter = 3 leaves no hole"), std::string::npos) << tight;
  EXPECT_NE(tight.find("valid: mean_diameter >= 2 wire_diameter = 4"), std::string::npos) << tight;
}

}  // namespace
}  // namespace frep::parts
