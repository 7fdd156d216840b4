// SPDX-License-Identifier: MIT
// Writer of the .frep text format: any model back as text that reads back as the same model
// (model::equal), with shared nodes and shared subformulas written once as `let`s.
#pragma once

#include <string>

#include "frep/exchange/frep_reader.hpp"
#include "frep/model/shape.hpp"

namespace frep::exchange {

/// Options of print_frep().
struct PrintOptions {
  /// First comment line of the output (without '#'); empty writes none.
  std::string header = "written by frep";
  /// A node printed longer than this many characters becomes a `let`, for readability.
  std::size_t max_inline = 100;
};

/// The .frep text of `shape`, exported as `name`. Formula parameters (model::param) become
/// `param` statements. Throws Error(Unsupported) for what the format cannot say: a formula
/// parameter named like a variable or keyword (x, pi, let, ...) or given two values.
std::string print_frep(const model::Shape& shape, const std::string& name = "model",
                       const PrintOptions& options = {});

/// The .frep text of a whole file: its parameters (values, ranges, units, docs), materials
/// and bodies; parse_frep() of the text gives the same parameters, materials and bodies.
std::string print_frep(const FrepFile& file, const PrintOptions& options = {});

}  // namespace frep::exchange
