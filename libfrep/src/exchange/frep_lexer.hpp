// SPDX-License-Identifier: MIT
// Tokens of the .frep language, the hand-written lexer, and the source text that error messages
// quote (file:line:col, the line, a caret under the column).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace frep::exchange::detail {

/// A place in a source text: 1-based line and column (columns count code points), byte offset.
struct Loc {
  int line = 1;
  int col = 1;
  std::size_t offset = 0;
};

/// A named source text. Messages quote its lines.
class Source {
 public:
  Source(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {}

  const std::string& name() const { return name_; }
  std::string_view text() const { return text_; }
  /// "name:line:col".
  std::string where(Loc at) const;
  /// "name:line:col: error: message", the source line, and a caret under the column.
  std::string format(Loc at, const std::string& message, const char* severity = "error") const;
  /// Throws frep::Error(Parse) with where() = where(at) and what() = format(at, message).
  [[noreturn]] void fail(Loc at, const std::string& message) const;

 private:
  std::string name_;
  std::string text_;
};

enum class Tok {
  End,
  Ident,
  Number,
  String,
  LParen,
  RParen,
  LBracket,
  RBracket,
  LBrace,
  RBrace,
  Comma,
  Semicolon,
  Colon,
  Assign,  // =
  Eq,      // ==
  Ne,      // !=
  Lt,
  Le,
  Gt,
  Ge,
  Plus,
  Minus,
  Star,
  Slash,
  Percent,
  Caret,
  Bang,
  AndAnd,
  OrOr,
};

struct Token {
  Tok kind = Tok::End;
  std::string text;  ///< identifier, string contents (unescaped), or the spelling
  double number = 0;
  Loc loc;
};

/// A `#` comment: its text after '#', trimmed, and whether code precedes it on its line.
struct Comment {
  Loc loc;
  std::string text;
  bool trailing = false;
};

struct Lexed {
  std::vector<Token> tokens;  ///< ends with one Tok::End
  std::vector<Comment> comments;
};

/// Splits `source` into tokens. Throws (Source::fail) on an unexpected character, an
/// unterminated string, a malformed or too large number.
Lexed lex(const Source& source);

/// The token as messages quote it: "'foo'", "number 2.5", "string \"a\"", "end of file".
std::string describe(const Token& t);
/// The spelling of a token kind, e.g. "')'".
std::string spelling(Tok kind);

/// True for the language's keywords (param, let, material, export, use, as, in, part, and, or,
/// not); they cannot name values.
bool is_keyword(std::string_view word);

/// True for a valid identifier spelling ([A-Za-z_][A-Za-z0-9_]*).
bool is_identifier(std::string_view word);

}  // namespace frep::exchange::detail
