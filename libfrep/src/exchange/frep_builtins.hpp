// SPDX-License-Identifier: MIT
// The shape functions of the .frep language. One function per model node kind, derived from the
// node kind table (its spelling, its parameter names in order, its arity), plus a few aliases
// (blend, cube, truncated_cone, parametric_sphere, matrix). The reader binds calls against these
// signatures; the writer prints nodes through the same signatures, so the two cannot disagree.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "frep/model/expr.hpp"
#include "frep/model/node_kind.hpp"
#include "frep/model/shape.hpp"

namespace frep::exchange::detail {

enum class SlotType {
  Shape,    ///< one child shape
  Shapes,   ///< every remaining positional shape (lists of shapes are flattened)
  Number,   ///< a number (no x, y, z, u, v)
  Flag,     ///< true / false (stored as 1 / 0)
  Formula,  ///< a formula in x, y, z (or a number)
  Triple,   ///< three formulas in u, v: (x(u, v), y(u, v), z(u, v))
};

/// One argument of a shape function, in positional order.
struct Slot {
  std::string name;
  SlotType type = SlotType::Number;
};

/// Consecutive Number/Flag slots that may be given together as one list: axis = [ax, ay, az].
/// A list given positionally at the group's first slot fills the whole group.
struct Group {
  std::string name;
  std::vector<std::string> members;
  bool print_whole = false;  ///< the writer prints `name = [...]` rather than each member
  bool matrix = false;       ///< 12 members m00..m23 given as 3 rows (or 4, last 0 0 0 1)
};

/// A call's arguments after binding, by slot name (defaults filled in).
struct Bound {
  std::vector<model::Shape> shapes;
  std::vector<model::Expr> formulas;
  std::map<std::string, double, std::less<>> values;

  bool has(std::string_view name) const { return values.find(name) != values.end(); }
  /// The value of `name`; precondition: has(name).
  double operator[](std::string_view name) const { return values.find(name)->second; }
};

/// A shape function of the language.
struct Callable {
  std::string name;
  std::optional<model::NodeKind> kind;  ///< set when this is the canonical spelling of a kind
  std::vector<Slot> slots;
  std::vector<Group> groups;
  std::map<std::string, double> defaults;
  std::map<std::string, std::string> same_as;  ///< a default taken from another slot
  std::map<std::string, std::string> aliases;  ///< another name for a slot or group
  std::vector<std::string> optional;           ///< may be absent; the builder decides
  std::function<model::Shape(const Bound&)> build;
  /// For the writer: every Number/Flag slot's value in a node of `kind`.
  std::function<std::map<std::string, double>(const model::Shape&)> values_of;

  const Slot* slot(std::string_view n) const;
  const Group* group(std::string_view n) const;
  const Group* group_of(std::string_view member) const;
  /// e.g. "rotate(shape, axis = [ax, ay, az], angle)".
  std::string usage() const;
  /// Every name a keyword argument may use (slots, groups, aliases).
  std::vector<std::string> argument_names() const;
};

/// Every shape function, canonical ones first, in node kind order.
std::span<const Callable> shape_callables();

/// The shape function called `name`, or nullptr.
const Callable* find_shape_callable(std::string_view name);

/// The canonical function of `kind` (the one the writer uses).
const Callable& callable_for(model::NodeKind kind);

/// A scalar function of formulas: sin, sqrt, min, atan2, ...
struct MathFunction {
  std::string_view name;
  int min_args, max_args;  ///< max_args < 0: any number (min, max)
  model::ExprOp op;        ///< the operation (Const for the functions lowered by the reader)
};

/// Every scalar function, and the one called `name` (or nullptr).
std::span<const MathFunction> math_functions();
const MathFunction* find_math_function(std::string_view name);

/// The spelling of a unary or binary ExprOp as a function ("sin", "atan2"; "" for + - * / ^).
std::string_view function_spelling(model::ExprOp op);

}  // namespace frep::exchange::detail
