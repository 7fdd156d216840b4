// SPDX-License-Identifier: MIT
// Recursive-descent parser of .frep text into the syntax tree.
#include "frep_parser.hpp"

#include <algorithm>
#include <cctype>

#include "suggest.hpp"

namespace frep::exchange::detail {
namespace {

// Deeper nesting is refused rather than risking the stack (the evaluator recurses as deep).
constexpr int kMaxDepth = 200;
// The height of a syntax tree, which bounds the evaluator's recursion the same way.
constexpr int kMaxHeight = 1000;

const std::vector<std::string>& statement_words() {
  static const std::vector<std::string> w = {"param", "let", "material", "export", "use"};
  return w;
}

class Parser {
 public:
  explicit Parser(const Source& src) : src_(src), lexed_(lex(src)) {}

  Program program() {
    Program prog;
    // The description: the comment lines that open the file, up to a blank line or code.
    const std::size_t code = lexed_.tokens.front().loc.offset;
    int line = 0;
    for (const auto& c : lexed_.comments) {
      if (c.trailing || c.loc.offset > code || (line && c.loc.line != line + 1)) break;
      if (c.text.empty()) break;
      prog.description += (line ? " " : "") + c.text;
      line = c.loc.line;
    }
    while (peek().kind != Tok::End) {
      if (peek().kind == Tok::Semicolon) {
        take();
        continue;
      }
      prog.stmts.push_back(statement());
    }
    prog.end = peek().loc;
    return prog;
  }

  Ast single_expression() {
    Ast e = expression();
    if (peek().kind != Tok::End) fail_here("expected the end of the value");
    return e;
  }

 private:
  const Token& peek(std::size_t ahead = 0) const {
    return lexed_.tokens[std::min(i_ + ahead, lexed_.tokens.size() - 1)];
  }
  const Token& take() {
    const Token& t = lexed_.tokens[i_];
    if (i_ + 1 < lexed_.tokens.size()) ++i_;
    return t;
  }
  bool is_word(const Token& t, std::string_view w) const {
    return t.kind == Tok::Ident && t.text == w;
  }
  bool accept(Tok k) {
    if (peek().kind != k) return false;
    take();
    return true;
  }
  bool accept_word(std::string_view w) {
    if (!is_word(peek(), w)) return false;
    take();
    return true;
  }

  [[noreturn]] void fail_here(const std::string& expected) const {
    src_.fail(peek().loc, expected + ", got " + describe(peek()));
  }
  const Token& expect(Tok k, const std::string& context) {
    if (peek().kind != k) fail_here("expected " + spelling(k) + " " + context);
    return take();
  }
  const Token& expect_name(const std::string& context) {
    if (peek().kind != Tok::Ident || is_keyword(peek().text))
      fail_here("expected a name " + context);
    return take();
  }

  // The trailing comment on the line of `line`, if any.
  const Comment* trailing_comment(int line) const {
    for (const auto& c : lexed_.comments)
      if (c.trailing && c.loc.line == line) return &c;
    return nullptr;
  }

  Stmt statement() {
    const Token& t = peek();
    if (t.kind != Tok::Ident || !is_keyword(t.text) ||
        std::find(statement_words().begin(), statement_words().end(), t.text) ==
            statement_words().end()) {
      std::string hint;
      if (t.kind == Tok::Ident) hint = did_you_mean(t.text, statement_words());
      src_.fail(t.loc, "expected a statement (param, let, material, export or use), got " +
                           describe(t) + hint);
    }
    Stmt s;
    s.loc = t.loc;
    const std::string word = take().text;
    if (word == "param") return param(std::move(s));
    if (word == "let") {
      s.kind = Stmt::Kind::Let;
      s.name_loc = peek().loc;
      s.name = expect_name("after 'let'").text;
      expect(Tok::Assign, "after 'let " + s.name + "'");
      s.value.push_back(expression());
      return s;
    }
    if (word == "material") return material(std::move(s));
    if (word == "export") {
      s.kind = Stmt::Kind::Export;
      s.value.push_back(expression());
      if (accept_word("as")) {
        s.label_loc = peek().loc;
        s.label = expect(Tok::String, "after 'as' (the body's name, e.g. \"rivet\")").text;
        if (s.label.empty()) src_.fail(s.label_loc, "expected a non-empty body name");
      }
      return s;
    }
    s.kind = Stmt::Kind::Use;  // "use"
    s.label_loc = peek().loc;
    s.label = expect(Tok::String, "after 'use' (a file name, e.g. \"bracket.frep\")").text;
    if (accept_word("as")) {
      s.name_loc = peek().loc;
      s.name = expect_name("after 'as'").text;
    }
    return s;
  }

  Stmt param(Stmt s) {
    s.kind = Stmt::Kind::Param;
    s.name_loc = peek().loc;
    s.name = expect_name("after 'param'").text;
    expect(Tok::Assign, "after 'param " + s.name + "' (a default value is required)");
    s.value.push_back(expression());
    if (accept_word("in")) {
      s.range_loc = peek().loc;
      expect(Tok::LBracket, "after 'in' (a range: [lo, hi])");
      s.range.push_back(expression());
      expect(Tok::Comma, "between the range's bounds");
      s.range.push_back(expression());
      expect(Tok::RBracket, "after the range's upper bound");
    }
    const int line = lexed_.tokens[i_ > 0 ? i_ - 1 : 0].loc.line;
    if (const Comment* c = trailing_comment(line)) split_unit(c->text, s.unit, s.doc);
    return s;
  }

  Stmt material(Stmt s) {
    s.kind = Stmt::Kind::Material;
    s.name_loc = peek().loc;
    s.name =
        expect_name("after 'material' (a built-in material such as steel, or a new name)").text;
    if (peek().kind != Tok::LBrace) return s;
    const Loc open = take().loc;
    s.has_block = true;
    while (!accept(Tok::RBrace)) {
      if (peek().kind == Tok::End)
        src_.fail(peek().loc,
                  "expected '}' to close the material block opened at " + src_.where(open));
      s.field_locs.push_back(peek().loc);
      s.field_names.push_back(expect_name("(a material property, e.g. density)").text);
      expect(Tok::Assign, "after '" + s.field_names.back() + "'");
      s.field_values.push_back(expression());
      accept(Tok::Comma);
    }
    return s;
  }

  struct DepthGuard {
    DepthGuard(Parser& p) : p_(p) {
      if (++p_.depth_ > kMaxDepth)
        p_.src_.fail(p_.peek().loc, "expression nested too deeply (more than " +
                                        std::to_string(kMaxDepth) + " levels)");
    }
    ~DepthGuard() { --p_.depth_; }
    Parser& p_;
  };

  // Every node knows its height, so a long chain (a + b + c + ...) is bounded like nesting.
  void finish(Ast& e) const {
    int h = 0;
    for (const auto& i : e.items) h = std::max(h, i.height);
    e.height = h + 1;
    if (e.height > kMaxHeight)
      src_.fail(e.loc, "expression too deep (more than " + std::to_string(kMaxHeight) +
                           " operations in a chain); split it with 'let'");
  }

  Ast binary(Tok op, Loc op_loc, Ast a, Ast b) const {
    Ast e;
    e.kind = Ast::Kind::Binary;
    e.loc = a.loc;
    e.op_loc = op_loc;
    e.op = op;
    e.items.push_back(std::move(a));
    e.items.push_back(std::move(b));
    finish(e);
    return e;
  }

  Ast expression() {
    DepthGuard guard(*this);
    Ast e = conjunction();
    while (peek().kind == Tok::OrOr || is_word(peek(), "or")) {
      const Loc at = take().loc;
      e = binary(Tok::OrOr, at, std::move(e), conjunction());
    }
    return e;
  }

  Ast conjunction() {
    Ast e = comparison();
    while (peek().kind == Tok::AndAnd || is_word(peek(), "and")) {
      const Loc at = take().loc;
      e = binary(Tok::AndAnd, at, std::move(e), comparison());
    }
    return e;
  }

  static bool is_comparison(Tok k) {
    return k == Tok::Lt || k == Tok::Le || k == Tok::Gt || k == Tok::Ge || k == Tok::Eq ||
           k == Tok::Ne;
  }

  Ast comparison() {
    Ast e = sum();
    if (is_comparison(peek().kind)) {
      const Token& t = take();
      const Tok op = t.kind;
      e = binary(op, t.loc, std::move(e), sum());
      if (is_comparison(peek().kind))
        fail_here("expected the end of the comparison (chained comparisons need 'and')");
    }
    return e;
  }

  Ast sum() {
    Ast e = term();
    while (peek().kind == Tok::Plus || peek().kind == Tok::Minus) {
      const Token& t = take();
      const Tok op = t.kind;
      e = binary(op, t.loc, std::move(e), term());
    }
    return e;
  }

  Ast term() {
    Ast e = unary();
    while (peek().kind == Tok::Star || peek().kind == Tok::Slash || peek().kind == Tok::Percent) {
      const Token& t = take();
      const Tok op = t.kind;
      e = binary(op, t.loc, std::move(e), unary());
    }
    return e;
  }

  Ast unary() {
    DepthGuard guard(*this);
    const Token& t = peek();
    if (t.kind == Tok::Minus || t.kind == Tok::Plus || t.kind == Tok::Bang || is_word(t, "not")) {
      Ast e;
      e.kind = Ast::Kind::Unary;
      e.loc = e.op_loc = t.loc;
      e.op = t.kind == Tok::Ident ? Tok::Bang : t.kind;
      take();
      e.items.push_back(unary());
      finish(e);
      return e;
    }
    return power();
  }

  Ast power() {
    Ast base = primary();
    if (peek().kind != Tok::Caret) return base;
    const Loc at = take().loc;
    return binary(Tok::Caret, at, std::move(base), unary());
  }

  [[noreturn]] void fail_value() const {
    std::string hint;
    if (peek().kind == Tok::Ident && is_keyword(peek().text))
      hint = " ('" + peek().text + "' is a keyword)";
    src_.fail(peek().loc, "expected a value (a number, a name, a call, '(' or '['), got " +
                              describe(peek()) + hint);
  }

  Ast primary() {
    const Token& t = peek();
    Ast e;
    e.loc = t.loc;
    switch (t.kind) {
      case Tok::Number:
        e.kind = Ast::Kind::Number;
        e.number = t.number;
        e.text = t.text;
        take();
        return e;
      case Tok::String:
        e.kind = Ast::Kind::String;
        e.text = t.text;
        take();
        return e;
      case Tok::LParen: {
        take();
        Ast first = expression();
        if (accept(Tok::RParen)) return first;
        if (peek().kind != Tok::Comma)
          fail_here("expected ')' to close '(' at " + src_.where(e.loc));
        e.kind = Ast::Kind::List;
        e.items.push_back(std::move(first));
        while (accept(Tok::Comma)) {
          if (peek().kind == Tok::RParen) break;
          e.items.push_back(expression());
        }
        expect(Tok::RParen, "to close '(' at " + src_.where(e.loc));
        finish(e);
        return e;
      }
      case Tok::LBracket: {
        take();
        e.kind = Ast::Kind::List;
        while (!accept(Tok::RBracket)) {
          e.items.push_back(expression());
          if (accept(Tok::Comma)) continue;
          if (peek().kind != Tok::RBracket)
            fail_here("expected ',' or ']' to close '[' at " + src_.where(e.loc));
        }
        finish(e);
        return e;
      }
      case Tok::Ident:
        break;
      default:
        fail_value();
    }
    if (t.text == "part") {
      take();
      if (peek().kind != Tok::Ident || is_keyword(peek().text) || peek(1).kind != Tok::LParen)
        fail_here("expected a part call after 'part', e.g. part ball_bearing(bore = 20),");
      Ast c = call();
      c.loc = e.loc;
      c.part = true;
      return c;
    }
    if (is_keyword(t.text)) fail_value();
    if (peek(1).kind == Tok::LParen) return call();
    e.kind = Ast::Kind::Name;
    e.text = t.text;
    take();
    return e;
  }

  Ast call() {
    Ast e;
    e.kind = Ast::Kind::Call;
    e.loc = e.op_loc = peek().loc;
    e.text = take().text;
    const Loc open = take().loc;  // '('
    while (!accept(Tok::RParen)) {
      e.arg_locs.push_back(peek().loc);
      if (peek().kind == Tok::Ident && !is_keyword(peek().text) && peek(1).kind == Tok::Assign) {
        e.arg_names.push_back(take().text);
        take();  // '='
      } else {
        e.arg_names.emplace_back();
      }
      e.items.push_back(expression());
      if (accept(Tok::Comma)) continue;
      if (peek().kind != Tok::RParen)
        fail_here("expected ',' or ')' after argument " + std::to_string(e.items.size()) + " of " +
                  e.text + "(...) opened at " + src_.where(open));
    }
    finish(e);
    return e;
  }

  const Source& src_;
  Lexed lexed_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

struct UnitWord {
  std::string_view word, unit;
};
// Only words that are not also ordinary words ("in", "m", "N" are); any other unit is written
// in brackets: "# [N/m] stiffness".
constexpr UnitWord kUnitWords[] = {
    {"mm", "mm"},         {"millimetres", "mm"}, {"millimeters", "mm"},  {"millimetre", "mm"},
    {"millimeter", "mm"}, {"cm", "cm"},          {"deg", "deg"},         {"degrees", "deg"},
    {"degree", "deg"},    {"rad", "rad"},        {"radians", "rad"},     {"turns", "turns"},
    {"Pa", "Pa"},         {"kPa", "kPa"},        {"MPa", "MPa"},         {"GPa", "GPa"},
    {"kg", "kg"},         {"N/mm", "N/mm"},      {"mm/turn", "mm/turn"},
};

}  // namespace

bool is_unit_word(const std::string& word) {
  for (const auto& u : kUnitWords)
    if (u.word == word) return true;
  return false;
}

void split_unit(const std::string& comment, std::string& unit, std::string& doc) {
  const auto trim = [](std::string s) {
    const auto sp = [](char c) { return c == ' ' || c == '\t'; };
    while (!s.empty() && sp(s.front())) s.erase(s.begin());
    while (!s.empty() && sp(s.back())) s.pop_back();
    return s;
  };
  unit.clear();
  doc = trim(comment);
  if (!doc.empty() && doc.front() == '[') {  // "[unit] doc": any unit, even an empty one
    if (const auto close = doc.find(']'); close != std::string::npos) {
      unit = trim(doc.substr(1, close - 1));
      doc = trim(doc.substr(close + 1));
      return;
    }
  }
  std::size_t e = 0;
  while (e < doc.size() && doc[e] != ' ' && doc[e] != '\t' && doc[e] != ',' && doc[e] != ';' &&
         doc[e] != ':')
    ++e;
  // A unit word counts when a separator or the end follows it: "# mm: radius", "# deg".
  if (e < doc.size() && doc[e] != ',' && doc[e] != ';' && doc[e] != ':') return;
  const std::string first = doc.substr(0, e);
  for (const auto& u : kUnitWords) {
    if (u.word != first) continue;
    unit = std::string(u.unit);
    std::string rest = doc.substr(e);
    if (!rest.empty() && (rest[0] == ',' || rest[0] == ';' || rest[0] == ':')) rest.erase(0, 1);
    doc = trim(rest);
    return;
  }
}

Program parse_program(const Source& source) {
  return Parser(source).program();
}

Ast parse_expression(const Source& source) {
  return Parser(source).single_expression();
}

}  // namespace frep::exchange::detail
