// SPDX-License-Identifier: MIT
// STEP writer on OpenCASCADE's XDE: each body a named product with its material colour, in
// millimetres, AP214 by default or AP242; a model of several bodies is an assembly of them.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "frep/exchange/brep.hpp"
#include "frep/exchange/frep_reader.hpp"

namespace frep::exchange {

/// The STEP application protocol written (OCCT's "write.step.schema").
enum class StepSchema {
  Ap214,  ///< AP214 (ISO 10303-214, "AP214IS"), read by every CAD system
  Ap242,  ///< AP242 (ISO 10303-242, "AP242DIS")
};

/// "ap214" or "ap242" (any case); throws Error(InvalidParameter) naming the valid spellings.
StepSchema parse_step_schema(std::string_view text);
std::string_view to_string(StepSchema schema);

/// Options of write_step(). Every field has a default.
struct StepOptions {
  StepSchema schema = StepSchema::Ap214;
  BrepOptions brep = {};  ///< how each body becomes a BRep (exact, mesh, auto; face budget)
  /// Name of the top product (the assembly, with several bodies); empty: the file's stem.
  std::string name = {};
};

/// What write_step() wrote.
struct StepReport {
  std::vector<BrepBody> bodies;  ///< per body, without the BREP text
  std::size_t bytes = 0;         ///< size of the file
  double seconds = 0;            ///< wall time: lowering, meshing, writing
};

/// How check_step() reads a STEP file back with OCCT's XDE reader.
enum class StepReadBack {
  /// Shapes of planar faces only without the reader's shape healing, the others with it; a file
  /// that fails so is judged on a read with healing throughout (Healed).
  Fast,
  PlanarUnhealed,  ///< as Fast, without the second read
  Healed,          ///< with the reader's shape healing (ShapeFix_Shape) throughout, its default
};

/// The check write_step() makes of its file before renaming it into place: `path`, read back
/// with OCCT's XDE reader, holds every body of `bodies` by its name as BRepCheck-valid
/// BrepBody::solids closed solids of BrepBody::volume within 0.5 %. Returns one line per body
/// that fails ("body 'gear' reads back invalid (BRepCheck)") or one for a file that does not
/// read; empty when all pass. Throws Error(Evaluation) when OpenCASCADE fails.
std::vector<std::string> check_step(const std::filesystem::path& path,
                                    const std::vector<BrepBody>& bodies,
                                    StepReadBack how = StepReadBack::Fast);

/// Writes `bodies` (at least one) to the STEP file `path` (.step or .stp). The file is written
/// to a temporary file in the same folder and renamed, so a failure never leaves a partial
/// file (nor replaces an existing one), and the file is only put in place when it passes
/// check_step() (StepReadBack::Fast). OCCT's own console output is silenced.
/// Throws frep::Error as to_brep() does, Io when the file cannot be written, and
/// InvalidParameter for an empty body list.
StepReport write_step(const std::filesystem::path& path, const std::vector<Body>& bodies,
                      const StepOptions& options = {});

}  // namespace frep::exchange
