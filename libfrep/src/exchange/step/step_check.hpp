// SPDX-License-Identifier: MIT
// Private: the STEP writer's check of its own file before it is put in place (step_check.cpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "frep/exchange/brep.hpp"
#include "frep/exchange/step_writer.hpp"

namespace frep::exchange::step {

/// Reads the written file back as a receiving system would and checks every body: found by name,
/// BRepCheck-valid, as many closed solids as written, the same volume within 0.5 %. Returns the
/// bodies that fail, with what is wrong: a STEP that would not read back valid is not put in place.
/// Fast reads shapes of planar faces without the reader's shape healing (most of the reading of a
/// mesh-based body): one that passes so passes healed too, as healing only mends what its own
/// analysis finds wrong and a valid closed solid of the written volume gives it nothing to mend
/// (the round-trip test checks the healing read on the whole catalogue). A file that fails so is
/// judged on the default, healing read, so that no file a healing reader takes is refused.
std::vector<std::pair<std::size_t, std::string>> verify_step(
    const std::filesystem::path& file, const std::vector<const BrepBody*>& bodies,
    StepReadBack how);

}  // namespace frep::exchange::step
