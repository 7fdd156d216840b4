// SPDX-License-Identifier: MIT
// The parts a model can call: the registry of built-in parts (`part NAME(...)` in .frep) and
// the user's own library of .frep part files found on the library path (paper fig. 6: a new
// shape "is added to the library"). Kept in the core so the CLI, Python and FreeCAD agree.
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "frep/model/shape.hpp"
#include "frep/parts/part.hpp"

namespace frep::exchange {

/// A parameter of a part (a built-in part or a .frep file's `param`).
struct PartParameter {
  std::string name;
  double value = 0;          ///< current value (the default unless overridden)
  double default_value = 0;  ///< the value the part declares
  double lo = -std::numeric_limits<double>::infinity();  ///< valid range, inclusive
  double hi = std::numeric_limits<double>::infinity();
  std::string unit;      ///< e.g. "mm", "deg"; empty when not stated
  std::string doc;       ///< one line; empty when not stated
  std::string where;     ///< "file:line:col" of the declaration, empty for built-in parts
  bool integer = false;  ///< a count (teeth, balls): the value must be a whole number

  bool has_range() const {
    return lo > -std::numeric_limits<double>::infinity() ||
           hi < std::numeric_limits<double>::infinity();
  }
  /// "[lo, hi]" as written in .frep (an open side prints as inf).
  std::string range_text() const;
};

/// A built-in part: a named function from validated parameters to a shape.
struct PartDefinition {
  std::string name;         ///< snake_case, the spelling of `part NAME(...)`
  std::string description;  ///< one line
  std::vector<PartParameter> params;
  /// Builds the part's bodies from a value for every parameter (defaults filled, ranges checked
  /// by the caller); may throw frep::Error(InvalidParameter) for combinations the ranges cannot
  /// say.
  std::function<std::vector<parts::Body>(const std::map<std::string, double>& values)> build;
};

/// A set of built-in parts, looked up by name.
class PartRegistry {
 public:
  /// Adds `part`, replacing one of the same name.
  void add(PartDefinition part);
  const PartDefinition* find(std::string_view name) const;
  std::span<const PartDefinition> parts() const { return parts_; }

  /// The registry every reader uses by default: the parts catalogue (frep/parts/part.hpp) and
  /// the built-in samples (frep/parts/samples.hpp) as parts without parameters, a part of the
  /// catalogue replacing a sample of the same name.
  static const PartRegistry& builtin();

 private:
  std::vector<PartDefinition> parts_;
};

/// Builds `part` with `values` for some of its parameters (the rest take their defaults).
/// Throws frep::Error(InvalidParameter) naming an unknown parameter (with the valid ones) or a
/// value outside its range (with the range).
std::vector<parts::Body> build_part_bodies(const PartDefinition& part,
                                           const std::map<std::string, double>& values);
/// The union of build_part_bodies(), for a part used in an expression.
model::Shape build_part(const PartDefinition& part, const std::map<std::string, double>& values);

/// The user's own part folder: $XDG_DATA_HOME/frep/parts, else ~/.local/share/frep/parts
/// (empty when neither XDG_DATA_HOME nor HOME is set). Not created.
std::filesystem::path user_library_folder();

/// The folders scanned for part files, in priority order: every entry of the environment
/// variable FREP_PATH (colon-separated; empty entries skipped), then user_library_folder().
/// Folders that do not exist are kept (callers skip them), so messages can name them.
std::vector<std::filesystem::path> library_path();

/// A .frep part file found on the library path.
struct UserPart {
  std::string name;  ///< the file's stem, e.g. "my_bracket" for my_bracket.frep
  std::filesystem::path file;
  std::string description;  ///< the file's first comment line, without '#'
  std::vector<PartParameter> params;
  std::string error;  ///< the load error when the file does not parse, else empty
};

/// Every *.frep file directly inside `folders` (in order; a name found twice keeps the first),
/// each loaded to read its parameters. A file that fails to load is listed with its error.
std::vector<UserPart> find_user_parts(const std::vector<std::filesystem::path>& folders);

/// The file NAME.frep in the first of `folders` that has it.
std::optional<std::filesystem::path> find_part_file(
    std::string_view name, const std::vector<std::filesystem::path>& folders);

}  // namespace frep::exchange
