// SPDX-License-Identifier: MIT
// The part families of the catalogue, one source file each (internal to frep_parts).
#pragma once

#include <vector>

#include "frep/parts/part.hpp"

namespace frep::parts {

// Add a family here and one line to catalogue.cpp.

}  // namespace frep::parts
