// SPDX-License-Identifier: MIT
// The built-in sample models (the paper's examples), by name. The CLI's `<model>` argument and
// the README's main command use them until the .frep format and the parts library arrive.
#pragma once

#include <span>
#include <string_view>

#include "frep/model/shape.hpp"

namespace frep::parts {

struct Sample {
  std::string_view name;         ///< e.g. "rivet"
  std::string_view description;  ///< one line, citing the paper's figure
  model::Shape (*build)();
};

/// Every built-in sample, in a stable order; the first is the default of the main command.
std::span<const Sample> samples();

/// The sample called `name`, or nullptr.
const Sample* find_sample(std::string_view name);

}  // namespace frep::parts
