// SPDX-License-Identifier: MIT
// The material property list and the built-in material table.
#include "frep/parts/material.hpp"

#include <cmath>
#include <vector>

#include "frep/error.hpp"

namespace frep::parts {
namespace {

bool positive(double v) {
  return std::isfinite(v) && v > 0;
}
bool poisson_range(double v) {
  return std::isfinite(v) && v > -1 && v < 0.5;
}
bool damping_range(double v) {
  return std::isfinite(v) && v >= 0 && v < 1;
}
bool finite(double v) {
  return std::isfinite(v);
}

const MaterialProperty kProperties[] = {
    {"density", "kg/m3", "mass density", "density > 0", false, &positive, &Material::density},
    {"young", "Pa", "Young's modulus (elastic modulus)", "young > 0", false, &positive,
     &Material::young},
    {"poisson", "1", "Poisson's ratio", "-1 < poisson < 0.5", false, &poisson_range,
     &Material::poisson},
    {"damping", "1", "damping ratio (fraction of critical damping)", "0 <= damping < 1", false,
     &damping_range, &Material::damping},
    {"expansion", "1/K", "linear thermal expansion coefficient", "finite", false, &finite,
     &Material::expansion},
    {"yield", "Pa", "initial yield stress (makes the material elastoplastic)", "yield > 0", true,
     &positive, nullptr, &Material::yield_stress},
    {"hardening", "Pa", "derivative of the yield stress with respect to plastic strain", "finite",
     true, &finite, nullptr, &Material::hardening},
};

// Room-temperature values for design work, not for certification: where a property varies with
// temper or grade, the grade named in `description` is the one tabulated. Sources:
//  - steel: EN 1993-1-1 §3.2.6 (E, ν, α, ρ) and EN 10025-2 (S235 yield, t <= 16 mm);
//  - stainless steel: EN 10088-1 (1.4301: ρ, E, α) and EN 10088-2 (Rp0.2 of hot-rolled plate);
//  - aluminium 6061-T6, Ti-6Al-4V (grade 5, annealed), C36000 brass, C93200 bronze: ASM
//    Handbook vol. 2 (non-ferrous alloys) and the ASM / MatWeb data sheets of those grades;
//  - POM (acetal copolymer), PA6 (dry as moulded), PTFE (virgin): ISO 527 / ISO 11359 values of
//    typical supplier data sheets (tensile stress at yield as the yield stress);
//  - rubber (natural rubber, about 60 Shore A): E from Gent's hardness relation, ν close to 0.5.
//  - bearing steel 100Cr6: EN ISO 683-17 (grade), SKF / Schaeffler material data (ρ, E, ν, α);
//    the yield stress is the compressive Rp0.2 of the hardened steel;
//  - silicon nitride: ASTM F2094 and bearing-ball makers' data sheets (ρ, E, ν, α).
// Damping ratios are order-of-magnitude material values (loss factor η ≈ 2ζ, as tabulated by
// Cremer, Heckl & Petersson, "Structure-Borne Sound"); measure them for dynamic analyses.
// Hardening of the metals is the common bilinear assumption E / 100 (EN 1993-1-5 annex C);
// polymers and rubber have none tabulated.
std::vector<Material> make_table() {
  std::vector<Material> t;
  t.push_back({"steel",
               "structural steel S235 (EN 10025-2)",
               7850,
               210e9,
               0.30,
               0.0005,
               12e-6,
               235e6,
               2.1e9,
               {0.55, 0.56, 0.58}});
  t.push_back({"stainless_steel",
               "austenitic stainless steel 1.4301 / AISI 304, annealed",
               7900,
               200e9,
               0.30,
               0.0005,
               16e-6,
               210e6,
               2.0e9,
               {0.75, 0.76, 0.78}});
  t.push_back({"aluminium_6061",
               "aluminium alloy 6061-T6",
               2700,
               68.9e9,
               0.33,
               0.0005,
               23.6e-6,
               276e6,
               0.689e9,
               {0.85, 0.86, 0.88}});
  t.push_back({"brass",
               "free-cutting brass C36000 (CuZn36Pb3), half hard",
               8500,
               97e9,
               0.31,
               0.001,
               20.5e-6,
               310e6,
               0.97e9,
               {0.80, 0.65, 0.30}});
  t.push_back({"bronze",
               "bearing bronze C93200 (SAE 660)",
               8930,
               100e9,
               0.34,
               0.001,
               18e-6,
               125e6,
               1.0e9,
               {0.72, 0.50, 0.25}});
  t.push_back({"titanium",
               "titanium alloy Ti-6Al-4V (grade 5), annealed",
               4430,
               113.8e9,
               0.342,
               0.0005,
               8.6e-6,
               880e6,
               1.138e9,
               {0.60, 0.58, 0.55}});
  t.push_back({"bearing_steel",
               "through-hardened bearing steel 100Cr6 (EN ISO 683-17, AISI 52100), about 62 HRC",
               7810,
               210e9,
               0.30,
               0.0005,
               11.9e-6,
               2000e6,
               2.1e9,
               {0.62, 0.64, 0.68}});
  t.push_back({"silicon_nitride",
               "silicon nitride Si3N4, bearing grade (ASTM F2094 class I); brittle",
               3200,
               310e9,
               0.27,
               0.0002,
               3.2e-6,
               std::nullopt,
               std::nullopt,
               {0.20, 0.21, 0.23}});
  t.push_back({"pom",
               "polyoxymethylene (acetal copolymer, POM-C)",
               1410,
               2.8e9,
               0.35,
               0.015,
               110e-6,
               64e6,
               std::nullopt,
               {0.95, 0.95, 0.92}});
  t.push_back({"nylon6",
               "polyamide 6 (PA6), dry as moulded",
               1130,
               3.0e9,
               0.39,
               0.02,
               80e-6,
               85e6,
               std::nullopt,
               {0.93, 0.90, 0.82}});
  t.push_back({"ptfe",
               "polytetrafluoroethylene (virgin PTFE)",
               2170,
               0.5e9,
               0.46,
               0.05,
               120e-6,
               10e6,
               std::nullopt,
               {0.98, 0.98, 0.98}});
  t.push_back({"rubber",
               "natural rubber vulcanisate, about 60 Shore A",
               1100,
               4.5e6,
               0.49,
               0.05,
               220e-6,
               std::nullopt,
               std::nullopt,
               {0.10, 0.10, 0.10}});
  return t;
}

}  // namespace

std::span<const MaterialProperty> material_properties() {
  return kProperties;
}

const MaterialProperty* find_material_property(std::string_view key) {
  for (const auto& p : kProperties)
    if (p.key == key) return &p;
  return nullptr;
}

std::optional<double> get_property(const Material& m, const MaterialProperty& p) {
  if (p.value) return m.*(p.value);
  return m.*(p.maybe);
}

void set_property(Material& m, const MaterialProperty& p, double value) {
  if (p.value) {
    m.*(p.value) = value;
  } else {
    m.*(p.maybe) = value;
  }
}

void validate(const Material& m) {
  const std::string owner = "material " + m.name;
  for (const auto& p : kProperties) {
    const std::optional<double> v = get_property(m, p);
    if (v) require(p.in_range(*v), owner, std::string(p.key), *v, std::string(p.valid));
  }
  if (m.hardening && !m.yield_stress)
    throw Error(ErrorCode::InvalidParameter, "hardening",
                owner + ": hardening is given without a yield stress; valid: set yield too");
  static const char* const kChannel[] = {"color red", "color green", "color blue"};
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(m.color[std::size_t(i)]) && m.color[std::size_t(i)] >= 0 &&
                m.color[std::size_t(i)] <= 1,
            owner, kChannel[i], m.color[std::size_t(i)], "0 <= value <= 1");
}

std::span<const Material> builtin_materials() {
  static const std::vector<Material> table = make_table();
  return table;
}

const Material* find_material(std::string_view name) {
  for (const auto& m : builtin_materials())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace frep::parts
