// SPDX-License-Identifier: MIT
// The .frep evaluator: runs a parsed program's statements, giving its parameters, materials and
// exported bodies. Values are numbers and formulas (model::Expr; a formula uses x, y, z, u or
// v), shapes, lists and strings; parameters enter formulas as model::param, so a model keeps
// their names.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frep/exchange/frep_reader.hpp"
#include "frep/model/expr.hpp"
#include "frep/model/shape.hpp"
#include "frep_parser.hpp"

namespace frep::exchange::detail {

/// A value of the language.
struct Value {
  enum class Type { Scalar, Shape, List, String };
  Type type = Type::Scalar;
  Loc loc;  ///< where the expression that made it starts
  // Scalar: the formula, and its number when it uses no variable (parameters count as numbers).
  std::optional<model::Expr> expr;
  bool numeric = true;
  double number = 0;
  double size = 1;  ///< operations in the formula written out as a tree (bounded)
  std::optional<model::Shape> shape;
  std::vector<Value> list;
  std::string text;

  static Value scalar(model::Expr e, bool numeric, double number, Loc at);
  static Value of_shape(model::Shape s, Loc at);
  /// "a number", "a formula", "a shape", "a list of 3", "a string".
  std::string type_name() const;
};

/// A parsed file, kept for the calls of a part it defines.
struct Unit {
  Source source;
  Program program;
  std::filesystem::path path;            ///< canonical; empty for text not read from a file
  std::vector<std::string> param_names;  ///< in declaration order
};

/// Loads and parses the file at `path` (canonical); messages call it `name` (default: the
/// path). Throws Error(Io) or Error(Parse).
std::shared_ptr<const Unit> load_unit(const std::filesystem::path& path, std::string name = {});
/// Parses text into a unit.
std::shared_ptr<const Unit> make_unit(std::string name, std::string text,
                                      std::filesystem::path path);

/// State shared by the evaluation of a file and of every part file it calls.
struct Context {
  const PartRegistry* parts = nullptr;
  std::vector<std::filesystem::path> library;
  bool allow_files = true;
  std::map<std::string, std::shared_ptr<const Unit>> units;  ///< by canonical path
  std::vector<std::filesystem::path> active;                 ///< files being evaluated
};

/// A bad override: a name the file does not declare, or a value outside the range. The caller
/// turns it into an Error at the place the value came from (a -p option, a call's argument).
struct OverrideError {
  std::string name;
  std::string message;
};

/// Evaluates `unit` with `overrides` for its parameters. Throws Error(Parse) located in the
/// unit's source, or OverrideError.
FrepFile evaluate_unit(Context& ctx, const Unit& unit,
                       const std::map<std::string, double>& overrides);

/// Evaluates an expression of constants only (numbers, pi, arithmetic, math functions).
double evaluate_constant(const Source& source, const Ast& ast);

}  // namespace frep::exchange::detail
