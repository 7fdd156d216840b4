// SPDX-License-Identifier: MIT
// Reader of the .frep text format: a small language of parameters, formulas, shapes, materials
// and exports (see samples/README.md for the language). Every model node kind has a spelling;
// the spellings and parameter names come from the node kind table (model/node_kind.hpp).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "frep/exchange/part_library.hpp"
#include "frep/model/shape.hpp"
#include "frep/parts/material.hpp"

namespace frep::exchange {

/// One exported body: `export EXPR as "name"`, with the material current at that point.
struct Body {
  std::string name;
  model::Shape shape;
  std::optional<parts::Material> material;
  std::string where;  ///< "file:line:col" of the export statement
};

/// A parsed .frep file: its parameters (with their final values), the materials it defines, and
/// its exported bodies (an assembly when there are several).
struct FrepFile {
  std::string file;         ///< the name errors use for it
  std::string description;  ///< the first comment line of the file, without '#'
  std::vector<PartParameter> params;
  std::vector<parts::Material> materials;  ///< defined by `material NAME { ... }` blocks
  std::vector<Body> bodies;                ///< at least one

  /// The union of every body, in order (the body itself when there is one).
  model::Shape shape() const;
  const Body* find_body(std::string_view name) const;
  const PartParameter* find_param(std::string_view name) const;
};

/// Options of parse_frep() and load_frep().
struct ReadOptions {
  /// Parameter values replacing the defaults (`-p name=value`). A name the file does not
  /// declare, or a value outside the parameter's range, is an error.
  std::map<std::string, double> overrides = {};
  /// Folders searched for `use "file.frep"` (after the using file's own folder) and for
  /// `part NAME(...)` files; nullopt means library_path().
  std::optional<std::vector<std::filesystem::path>> library_path = std::nullopt;
  /// The built-in parts of `part NAME(...)`; nullptr means PartRegistry::builtin().
  const PartRegistry* parts = nullptr;
  /// When false, `use` and library part files are refused (no file is opened): for untrusted
  /// text, such as the fuzzer's.
  bool allow_files = true;
};

/// Parses and evaluates .frep `text`; `file_name` is the name messages use (and the folder
/// relative `use` paths start from, when it names a file).
/// Throws frep::Error(Parse) for a syntax, name or type error and for a builder's rejection, with
/// where() = "file:line:col" and what() =
///   "file:line:col: error: <what was expected>\n<the source line>\n<a caret under the place>";
/// throws frep::Error(InvalidParameter) with where() = the parameter name for a bad override.
FrepFile parse_frep(std::string_view text, std::string_view file_name = "<input>",
                    const ReadOptions& options = {});

/// Reads and parses the file at `path`; throws Error(Io) when it cannot be read.
FrepFile load_frep(const std::filesystem::path& path, const ReadOptions& options);
FrepFile load_frep(const std::filesystem::path& path,
                   const std::map<std::string, double>& overrides = {});

/// Parses "name=value" as given to `-p`; the value is a number or a constant expression
/// ("2.5", "pi/4", "3*2"). Throws Error(InvalidParameter) naming the text.
std::pair<std::string, double> parse_override(std::string_view text);

}  // namespace frep::exchange
