// SPDX-License-Identifier: MIT
// The .frep syntax tree and its recursive-descent parser.
//
//   program   := { statement [';'] }
//   statement := 'param' NAME '=' expr [ 'in' '[' expr ',' expr ']' ]
//              | 'let' NAME '=' expr
//              | 'material' NAME [ '{' { NAME '=' expr [','] } '}' ]
//              | 'export' expr [ 'as' STRING ]
//              | 'use' STRING [ 'as' NAME ]
//   expr      := and { ('||' | 'or') and }
//   and       := cmp { ('&&' | 'and') cmp }
//   cmp       := sum [ ('<' | '<=' | '>' | '>=' | '==' | '!=') sum ]
//   sum       := term { ('+' | '-') term }
//   term      := unary { ('*' | '/' | '%') unary }
//   unary     := ('-' | '+' | '!' | 'not') unary | power
//   power     := primary [ ('^' | '**') unary ]          (right-associative)
//   primary   := NUMBER | STRING | NAME | call | 'part' call
//              | '(' expr ')' | '(' expr ',' expr { ',' expr } ')' | '[' [ expr { ',' expr } ] ']'
//   call      := NAME '(' [ arg { ',' arg } ] [','] ')'      arg := [ NAME '=' ] expr
// Newlines are white space: every statement starts with its keyword.
#pragma once

#include <string>
#include <vector>

#include "frep_lexer.hpp"

namespace frep::exchange::detail {

/// An expression of the syntax tree.
struct Ast {
  enum class Kind { Number, String, Name, Unary, Binary, Call, List };
  Kind kind = Kind::Number;
  Loc loc;     ///< where the expression starts
  Loc op_loc;  ///< Unary / Binary: the operator; Call: the callee's name
  double number = 0;
  std::string text;  ///< Name: the name; String: its text; Call: the callee
  Tok op = Tok::End;
  bool part = false;                   ///< Call written `part NAME(...)`
  int height = 1;                      ///< 1 + the largest height of the items
  std::vector<Ast> items;              ///< operands, list items, or call arguments' values
  std::vector<std::string> arg_names;  ///< Call: "" for a positional argument
  std::vector<Loc> arg_locs;           ///< Call: where each argument (its name, if any) starts
};

/// A statement of the syntax tree.
struct Stmt {
  enum class Kind { Param, Let, Material, Export, Use };
  Kind kind = Kind::Let;
  Loc loc;
  std::string name;  ///< Param/Let/Material: the name; Use: the alias (may be empty)
  Loc name_loc;
  std::vector<Ast> value;  ///< Param/Let: the value; Export: the shape (0 or 1 items)
  std::vector<Ast> range;  ///< Param: lo, hi (0 or 2 items)
  Loc range_loc;
  std::string unit, doc;  ///< Param: from the trailing comment
  bool has_block = false;
  std::vector<std::string> field_names;  ///< Material block
  std::vector<Loc> field_locs;
  std::vector<Ast> field_values;
  std::string label;  ///< Export: the "as" name; Use: the path
  Loc label_loc;
};

struct Program {
  std::vector<Stmt> stmts;
  std::string description;  ///< the comment lines opening the file, joined by spaces
  Loc end;                  ///< the end of the text
};

/// Parses `source`. Throws (Source::fail) on a syntax error, saying what was expected.
Program parse_program(const Source& source);

/// Parses `source` as one expression (for `-p name=value` values).
Ast parse_expression(const Source& source);

/// Splits a parameter's trailing comment into a unit and a doc: "mm: shaft radius" gives
/// ("mm", "shaft radius") (a unit word then ':', ';', ',' or the end); "[N/m] rate" gives
/// ("N/m", "rate") (any unit); other text is all doc.
void split_unit(const std::string& comment, std::string& unit, std::string& doc);

/// True when `word` is one of the unit words split_unit() recognises (mm, deg, ...).
bool is_unit_word(const std::string& word);

}  // namespace frep::exchange::detail
