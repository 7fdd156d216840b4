// SPDX-License-Identifier: MIT
// Materials of parts (paper fig. 9): elastic and elastoplastic properties, colour, and the
// built-in table. The property list is data (material_properties()), read by the .frep format,
// the CLI and the bindings, so a new property is added in one place.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace frep::parts {

/// A material. SI units (kg, m, s, Pa, K), unlike lengths of shapes, which are in mm.
/// Elastic when yield_stress is empty; elastoplastic (paper fig. 9) when it is set.
struct Material {
  std::string name;         ///< snake_case identifier, e.g. "steel" (the .frep spelling)
  std::string description;  ///< grade or standard, e.g. "structural steel S235 (EN 10025-2)"
  double density = 0;       ///< kg/m³, > 0
  double young = 0;         ///< Young's modulus, Pa, > 0
  double poisson = 0;       ///< Poisson's ratio, -1 < ν < 0.5
  double damping = 0;       ///< damping ratio ζ (fraction of critical), 0 <= ζ < 1
  double expansion = 0;     ///< linear thermal expansion coefficient, 1/K
  std::optional<double> yield_stress;  ///< initial yield stress, Pa, > 0 (elastoplastic)
  /// Derivative of the yield stress with respect to plastic strain (linear hardening), Pa;
  /// only meaningful with a yield stress.
  std::optional<double> hardening;
  std::array<double, 3> color = {0.7, 0.7, 0.7};  ///< RGB, each in [0, 1]

  bool elastoplastic() const { return yield_stress.has_value(); }
  bool operator==(const Material&) const = default;
};

/// One scalar property of Material, as the .frep `material NAME { key = value }` block and the
/// bindings spell it. `color` is not in this list (it is three numbers).
struct MaterialProperty {
  std::string_view key;    ///< .frep spelling, e.g. "young"
  std::string_view unit;   ///< e.g. "Pa"
  std::string_view doc;    ///< one line
  std::string_view valid;  ///< the valid range as text, e.g. "young > 0"
  bool optional;           ///< may be absent (yield_stress, hardening)
  bool (*in_range)(double);
  double Material::*value = nullptr;                 ///< required properties
  std::optional<double> Material::*maybe = nullptr;  ///< optional properties
};

/// Every scalar property, in display order.
std::span<const MaterialProperty> material_properties();

/// The property called `key`, or nullptr.
const MaterialProperty* find_material_property(std::string_view key);

/// The property's value in `m` (empty for an absent optional property).
std::optional<double> get_property(const Material& m, const MaterialProperty& p);
/// Sets the property (an optional one becomes present); does not validate.
void set_property(Material& m, const MaterialProperty& p, double value);

/// Throws frep::Error(InvalidParameter) naming the first property out of its range, e.g.
/// "material pom: poisson = 0.7 is out of range; valid: -1 < poisson < 0.5".
void validate(const Material& m);

/// The built-in table (steel, stainless_steel, aluminium_6061, brass, bronze, titanium,
/// bearing_steel, silicon_nitride, pom, nylon6, ptfe, rubber); room-temperature handbook values,
/// sources in material.cpp.
std::span<const Material> builtin_materials();

/// The built-in material called `name`, or nullptr.
const Material* find_material(std::string_view name);

}  // namespace frep::parts
