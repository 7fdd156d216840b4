// SPDX-License-Identifier: MIT
// The .frep lexer and the formatting of located error messages.
#include "frep_lexer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "frep/error.hpp"

namespace frep::exchange::detail {
namespace {

constexpr std::string_view kKeywords[] = {"param", "let", "use", "as",       "in",    "part",
                                          "and",   "or",  "not", "material", "export"};

bool is_ident_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_ident_char(char c) {
  return is_ident_start(c) || is_digit(c);
}
bool is_continuation(char c) {
  return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

// The character at `p` as a message shows it: printable ASCII as itself, the rest as a code.
std::string show_char(std::string_view text, std::size_t p) {
  const auto c = static_cast<unsigned char>(text[p]);
  if (c >= 0x20 && c < 0x7F) return std::string("'") + char(c) + "'";
  if (c >= 0xC0) {  // a UTF-8 sequence: quote it whole
    std::size_t e = p + 1;
    while (e < text.size() && is_continuation(text[e])) ++e;
    return std::string("'").append(text.substr(p, e - p)) + "'";
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "byte 0x%02X", unsigned(c));
  return buf;
}

class Lexer {
 public:
  explicit Lexer(const Source& src) : src_(src), text_(src.text()) {}

  Lexed run() {
    Lexed out;
    bool code_on_line = false;
    while (true) {
      skip_space(code_on_line);
      if (p_ >= text_.size()) break;
      const char c = text_[p_];
      if (c == '#') {
        Comment cm{here(), {}, code_on_line};
        std::size_t e = p_;
        while (e < text_.size() && text_[e] != '\n') ++e;
        cm.text = trim(text_.substr(p_ + 1, e - p_ - 1));
        advance_to(e);
        out.comments.push_back(std::move(cm));
        continue;
      }
      code_on_line = true;
      out.tokens.push_back(next());
    }
    Token end;
    end.kind = Tok::End;
    end.loc = here();
    out.tokens.push_back(end);
    return out;
  }

 private:
  Loc here() const { return loc_; }

  void advance() {
    if (text_[p_] == '\n') {
      ++loc_.line;
      loc_.col = 1;
    } else if (!is_continuation(text_[p_])) {
      ++loc_.col;
    }
    ++p_;
    loc_.offset = p_;
  }
  void advance_to(std::size_t e) {
    while (p_ < e) advance();
  }

  void skip_space(bool& code_on_line) {
    while (p_ < text_.size()) {
      const char c = text_[p_];
      if (c == '\n') {
        code_on_line = false;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
        return;
      }
      advance();
    }
  }

  static std::string trim(std::string_view s) {
    std::size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
    return std::string(s.substr(a, b - a));
  }

  Token make(Tok kind, std::size_t length) {
    Token t;
    t.kind = kind;
    t.loc = here();
    t.text = std::string(text_.substr(p_, length));
    advance_to(p_ + length);
    return t;
  }

  Token next() {
    const char c = text_[p_];
    const char d = p_ + 1 < text_.size() ? text_[p_ + 1] : '\0';
    if (is_ident_start(c)) {
      std::size_t e = p_;
      while (e < text_.size() && is_ident_char(text_[e])) ++e;
      return make(Tok::Ident, e - p_);
    }
    if (is_digit(c) || (c == '.' && is_digit(d))) return number();
    if (c == '"') return string();
    switch (c) {
      case '(':
        return make(Tok::LParen, 1);
      case ')':
        return make(Tok::RParen, 1);
      case '[':
        return make(Tok::LBracket, 1);
      case ']':
        return make(Tok::RBracket, 1);
      case '{':
        return make(Tok::LBrace, 1);
      case '}':
        return make(Tok::RBrace, 1);
      case ',':
        return make(Tok::Comma, 1);
      case ';':
        return make(Tok::Semicolon, 1);
      case ':':
        return make(Tok::Colon, 1);
      case '+':
        return make(Tok::Plus, 1);
      case '-':
        return make(Tok::Minus, 1);
      case '*':
        return d == '*' ? make(Tok::Caret, 2) : make(Tok::Star, 1);
      case '/':
        return make(Tok::Slash, 1);
      case '%':
        return make(Tok::Percent, 1);
      case '^':
        return make(Tok::Caret, 1);
      case '=':
        return d == '=' ? make(Tok::Eq, 2) : make(Tok::Assign, 1);
      case '!':
        return d == '=' ? make(Tok::Ne, 2) : make(Tok::Bang, 1);
      case '<':
        return d == '=' ? make(Tok::Le, 2) : make(Tok::Lt, 1);
      case '>':
        return d == '=' ? make(Tok::Ge, 2) : make(Tok::Gt, 1);
      case '&':
        if (d == '&') return make(Tok::AndAnd, 2);
        break;
      case '|':
        if (d == '|') return make(Tok::OrOr, 2);
        break;
      default:
        break;
    }
    src_.fail(here(), "unexpected character " + show_char(text_, p_) +
                          "; expected a name, a number, a string or an operator");
  }

  Token number() {
    const Loc start = here();
    std::size_t e = p_;
    while (e < text_.size() && is_digit(text_[e])) ++e;
    if (e < text_.size() && text_[e] == '.') {
      ++e;
      while (e < text_.size() && is_digit(text_[e])) ++e;
    }
    if (e < text_.size() && (text_[e] == 'e' || text_[e] == 'E')) {
      std::size_t f = e + 1;
      if (f < text_.size() && (text_[f] == '+' || text_[f] == '-')) ++f;
      if (f >= text_.size() || !is_digit(text_[f])) {
        advance_to(f);
        src_.fail(here(), "expected the exponent's digits in number '" +
                              std::string(text_.substr(start.offset, f - start.offset)) + "'");
      }
      while (f < text_.size() && is_digit(text_[f])) ++f;
      e = f;
    }
    const std::string spelled(text_.substr(p_, e - p_));
    if (e < text_.size() && (is_ident_start(text_[e]) || text_[e] == '.')) {
      advance_to(e);
      src_.fail(here(), "unexpected " + show_char(text_, e) + " after number " + spelled +
                            " (units go in comments, e.g. '# mm')");
    }
    // strtod is correctly rounded, so printed numbers read back to the same double.
    const double v = std::strtod(spelled.c_str(), nullptr);
    if (!std::isfinite(v)) src_.fail(start, "number " + spelled + " is too large for a double");
    Token t = make(Tok::Number, e - p_);
    t.number = v;
    return t;
  }

  Token string() {
    Token t;
    t.kind = Tok::String;
    t.loc = here();
    advance();  // opening quote
    while (true) {
      if (p_ >= text_.size() || text_[p_] == '\n')
        src_.fail(t.loc, "unterminated string; expected a closing '\"' on the same line");
      const char c = text_[p_];
      if (c == '"') {
        advance();
        return t;
      }
      if (c == '\\') {
        const Loc esc = here();
        advance();
        const char e = p_ < text_.size() ? text_[p_] : '\0';
        switch (e) {
          case '"':
          case '\\':
            t.text += e;
            break;
          case 'n':
            t.text += '\n';
            break;
          case 't':
            t.text += '\t';
            break;
          default:
            src_.fail(esc, "unknown escape in string; valid: \\\" \\\\ \\n \\t");
        }
        advance();
        continue;
      }
      t.text += c;
      advance();
    }
  }

  const Source& src_;
  std::string_view text_;
  std::size_t p_ = 0;
  Loc loc_;
};

}  // namespace

std::string Source::where(Loc at) const {
  return name_ + ":" + std::to_string(at.line) + ":" + std::to_string(at.col);
}

std::string Source::format(Loc at, const std::string& message, const char* severity) const {
  std::string out = where(at) + ": " + severity + ": " + message;
  // The line holding `at`, shown with a caret under its column (a long line is windowed).
  std::size_t b = std::min(at.offset, text_.size());
  while (b > 0 && text_[b - 1] != '\n') --b;
  std::size_t e = b;
  while (e < text_.size() && text_[e] != '\n') ++e;
  std::string line;
  int caret = 0;
  for (std::size_t i = b; i < e; ++i) {
    const char c = text_[i];
    if (i < at.offset && !is_continuation(c)) ++caret;
    const auto u = static_cast<unsigned char>(c);
    line += (u < 0x20 || u == 0x7F) ? ' ' : c;
  }
  constexpr int kWindow = 100;
  if (caret > kWindow) {  // keep the caret in view: drop code points from the left
    std::size_t cut = 0;
    int dropped = 0;
    while (cut < line.size() && dropped < caret - kWindow / 2) {
      ++cut;
      while (cut < line.size() && is_continuation(line[cut])) ++cut;
      ++dropped;
    }
    line = "..." + line.substr(cut);
    caret = caret - dropped + 3;
  }
  if (line.size() > 4 * kWindow) line = line.substr(0, 4 * kWindow) + "...";
  out += "\n" + line + "\n" + std::string(std::size_t(caret), ' ') + "^";
  return out;
}

void Source::fail(Loc at, const std::string& message) const {
  throw Error(ErrorCode::Parse, where(at), format(at, message));
}

Lexed lex(const Source& source) {
  return Lexer(source).run();
}

std::string spelling(Tok kind) {
  switch (kind) {
    case Tok::End:
      return "end of file";
    case Tok::Ident:
      return "a name";
    case Tok::Number:
      return "a number";
    case Tok::String:
      return "a string";
    case Tok::LParen:
      return "'('";
    case Tok::RParen:
      return "')'";
    case Tok::LBracket:
      return "'['";
    case Tok::RBracket:
      return "']'";
    case Tok::LBrace:
      return "'{'";
    case Tok::RBrace:
      return "'}'";
    case Tok::Comma:
      return "','";
    case Tok::Semicolon:
      return "';'";
    case Tok::Colon:
      return "':'";
    case Tok::Assign:
      return "'='";
    case Tok::Eq:
      return "'=='";
    case Tok::Ne:
      return "'!='";
    case Tok::Lt:
      return "'<'";
    case Tok::Le:
      return "'<='";
    case Tok::Gt:
      return "'>'";
    case Tok::Ge:
      return "'>='";
    case Tok::Plus:
      return "'+'";
    case Tok::Minus:
      return "'-'";
    case Tok::Star:
      return "'*'";
    case Tok::Slash:
      return "'/'";
    case Tok::Percent:
      return "'%'";
    case Tok::Caret:
      return "'^'";
    case Tok::Bang:
      return "'!'";
    case Tok::AndAnd:
      return "'&&'";
    case Tok::OrOr:
      return "'||'";
  }
  return "?";
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case Tok::Ident:
      return (is_keyword(t.text) ? "keyword '" : "'") + t.text + "'";
    case Tok::Number:
      return "number " + t.text;
    case Tok::String:
      return "string \"" + t.text + "\"";
    default:
      return spelling(t.kind);
  }
}

bool is_keyword(std::string_view word) {
  for (auto k : kKeywords)
    if (k == word) return true;
  return false;
}

bool is_identifier(std::string_view word) {
  if (word.empty() || !is_ident_start(word[0])) return false;
  for (char c : word)
    if (!is_ident_char(c)) return false;
  return true;
}

}  // namespace frep::exchange::detail
