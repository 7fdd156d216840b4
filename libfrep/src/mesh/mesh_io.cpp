// SPDX-License-Identifier: MIT
// Readers and writers of STL (binary, ASCII), OBJ, OFF and PLY meshes.
#include "frep/mesh/mesh_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string_view>

#include "frep/error.hpp"

namespace frep::mesh {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::uint32_t from_little_endian(std::uint32_t v) {
  if constexpr (std::endian::native == std::endian::big) {
    v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  }
  return v;
}

// Case-insensitive equality with a lower-case word, without allocating (STL keywords).
bool is_word(std::string_view tok, std::string_view word) {
  if (tok.size() != word.size()) return false;
  for (std::size_t i = 0; i < tok.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(tok[i])) != word[i]) return false;
  }
  return true;
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

[[noreturn]] void throw_io(const std::string& path, const std::string& verb, int err) {
  throw Error(ErrorCode::Io, path, "cannot " + verb + " '" + path + "': " + std::strerror(err));
}

// ---- writing -----------------------------------------------------------------------------------

// A buffered writer straight onto a file descriptor, so that every failure (a full disk
// included) is seen with its errno.
class Sink {
 public:
  Sink(int fd, const std::string& path) : fd_(fd), path_(path) { buf_.reserve(kFlushAt + 256); }

  void text(std::string_view s) {
    buf_.append(s);
    if (buf_.size() >= kFlushAt) flush();
  }
  void number(double v) {
    // Shortest text that reads back as the same double: round-trips like max_digits10, shorter.
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v == 0 ? 0.0 : v);
    buf_.append(tmp, r.ptr);
  }
  void integer(std::uint64_t v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
  }
  template <typename T>
  void little_endian(T v) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
    buf_.append(reinterpret_cast<const char*>(bytes), sizeof(T));
    if (buf_.size() >= kFlushAt) flush();
  }

  void flush() {
    std::size_t done = 0;
    while (done < buf_.size()) {
      const ssize_t w = ::write(fd_, buf_.data() + done, buf_.size() - done);
      if (w < 0) {
        if (errno == EINTR) continue;
        throw_io(path_, "write", errno);
      }
      done += std::size_t(w);
    }
    buf_.clear();
  }

 private:
  static constexpr std::size_t kFlushAt = std::size_t(1) << 20;
  int fd_;
  const std::string& path_;
  std::string buf_;
};

Vec3 unit_normal(const TriMesh& m, const Triangle& t) {
  const Vec3& a = m.vertices[t[0]];
  const Vec3 n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3(Vec3::Zero());
}

void write_stl_binary(Sink& s, const TriMesh& m, const std::string& path) {
  if (m.triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::Io, path, "cannot write '" + path + "': too many triangles for STL");
  }
  // The header must not start with "solid", or readers take the file for ASCII.
  char header[80] = {};
  std::snprintf(header, sizeof header, "binary STL written by frep, units mm");
  s.text(std::string_view(header, sizeof header));
  s.little_endian(std::uint32_t(m.triangles.size()));
  for (const Triangle& t : m.triangles) {
    const Vec3 n = unit_normal(m, t);
    for (int i = 0; i < 3; ++i) s.little_endian(float(n[i]));
    for (std::uint32_t v : t) {
      for (int i = 0; i < 3; ++i) s.little_endian(float(m.vertices[v][i]));
    }
    s.little_endian(std::uint16_t(0));
  }
}

void write_stl_ascii(Sink& s, const TriMesh& m) {
  s.text("solid frep\n");
  for (const Triangle& t : m.triangles) {
    const Vec3 n = unit_normal(m, t);
    s.text("  facet normal ");
    for (int i = 0; i < 3; ++i) {
      s.number(n[i]);
      s.text(i < 2 ? " " : "\n    outer loop\n");
    }
    for (std::uint32_t v : t) {
      s.text("      vertex ");
      for (int i = 0; i < 3; ++i) {
        s.number(m.vertices[v][i]);
        s.text(i < 2 ? " " : "\n");
      }
    }
    s.text("    endloop\n  endfacet\n");
  }
  s.text("endsolid frep\n");
}

void write_obj(Sink& s, const TriMesh& m) {
  s.text("# written by frep, units mm\n");
  for (const Vec3& p : m.vertices) {
    s.text("v ");
    for (int i = 0; i < 3; ++i) {
      s.number(p[i]);
      s.text(i < 2 ? " " : "\n");
    }
  }
  for (const Triangle& t : m.triangles) {
    s.text("f ");
    for (int i = 0; i < 3; ++i) {
      s.integer(std::uint64_t(t[i]) + 1);
      s.text(i < 2 ? " " : "\n");
    }
  }
}

void write_off(Sink& s, const TriMesh& m) {
  s.text("OFF\n# written by frep, units mm\n");
  s.integer(m.vertices.size());
  s.text(" ");
  s.integer(m.triangles.size());
  s.text(" 0\n");
  for (const Vec3& p : m.vertices) {
    for (int i = 0; i < 3; ++i) {
      s.number(p[i]);
      s.text(i < 2 ? " " : "\n");
    }
  }
  for (const Triangle& t : m.triangles) {
    s.text("3");
    for (std::uint32_t v : t) {
      s.text(" ");
      s.integer(v);
    }
    s.text("\n");
  }
}

// Binary little-endian with double coordinates: compact, and exact like the text formats.
void write_ply(Sink& s, const TriMesh& m) {
  s.text(
      "ply\nformat binary_little_endian 1.0\ncomment written by frep, units mm\nelement vertex ");
  s.integer(m.vertices.size());
  s.text("\nproperty double x\nproperty double y\nproperty double z\nelement face ");
  s.integer(m.triangles.size());
  s.text("\nproperty list uchar int vertex_indices\nend_header\n");
  for (const Vec3& p : m.vertices) {
    for (int i = 0; i < 3; ++i) s.little_endian(p[i] == 0 ? 0.0 : p[i]);
  }
  for (const Triangle& t : m.triangles) {
    s.little_endian(std::uint8_t(3));
    for (std::uint32_t v : t) s.little_endian(std::int32_t(v));
  }
}

// ---- reading: shared -------------------------------------------------------------------------

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw_io(path, "read", errno);
  std::string data;
  // One allocation of the right size: appending chunks to a growing string copies it many
  // times over for a file of hundreds of MB.
  struct stat st {};
  if (::fstat(::fileno(f), &st) == 0 && st.st_size > 0) data.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
  const bool failed = std::ferror(f);
  const int err = errno;
  std::fclose(f);
  if (failed) throw_io(path, "read", err);
  return data;
}

// Line 0 means "no line" (binary data).
[[noreturn]] void throw_parse(const std::string& path, std::size_t line, const std::string& what) {
  const std::string where = line > 0 ? path + ":" + std::to_string(line) : path;
  throw Error(ErrorCode::Parse, where, where + ": " + what);
}

// Whitespace-separated tokens of a text, with the line of each, '#' comments optional.
class Tokens {
 public:
  Tokens(std::string_view text, bool comments) : text_(text), comments_(comments) {}

  /// The next token on the current line, or an empty view at its end.
  std::string_view on_line() {
    skip_blanks();
    if (pos_ >= text_.size() || text_[pos_] == '\n') return {};
    return take();
  }
  /// Moves to the start of the next line.
  void next_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
  }
  /// The next token anywhere, or an empty view at the end of the text.
  std::string_view any() {
    for (;;) {
      skip_blanks();
      if (pos_ >= text_.size()) return {};
      if (text_[pos_] != '\n') return take();
      ++pos_;
      ++line_;
    }
  }
  bool at_end() {
    skip_blanks();
    while (pos_ < text_.size() && text_[pos_] == '\n') {
      ++pos_;
      ++line_;
      skip_blanks();
    }
    return pos_ >= text_.size();
  }
  std::size_t line() const { return line_; }
  std::size_t offset() const { return pos_; }

 private:
  void skip_blanks() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else if (comments_ && c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }
  std::string_view take() {
    const std::size_t start = pos_;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') break;
      if (comments_ && c == '#') break;
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }

  std::string_view text_;
  bool comments_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size() && std::isfinite(out);
}

bool parse_integer(std::string_view tok, long long& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size();
}

std::string shown(std::string_view tok) {
  return tok.empty() ? std::string("end of line") : "'" + std::string(tok.substr(0, 40)) + "'";
}

Vec3 read_point(Tokens& t, const std::string& path, bool same_line) {
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    const std::string_view tok = same_line ? t.on_line() : t.any();
    if (!parse_double(tok, p[i])) {
      throw_parse(path, t.line(), "expected a finite coordinate, found " + shown(tok));
    }
  }
  return p;
}

// Welds STL corners by exact position (0 and -0 are one position): an open-addressing table of
// vertex indices, since a large STL has millions of corners.
class Welder {
 public:
  Welder(TriMesh& m, std::size_t corners) : m_(m) {
    // A closed mesh has about half as many vertices as triangles, a sixth of its corners.
    std::size_t cap = 1024;
    while (cap < corners / 2) cap *= 2;
    slots_.assign(cap, kEmpty);
    m_.vertices.reserve(corners / 6 + 16);
  }

  std::uint32_t add(Vec3 p) {
    for (int i = 0; i < 3; ++i) {
      if (p[i] == 0) p[i] = 0;
    }
    if (2 * (m_.vertices.size() + 1) > slots_.size()) grow();
    std::size_t s = slot(p);
    while (slots_[s] != kEmpty) {
      if (m_.vertices[slots_[s]] == p) return slots_[s];
      s = (s + 1) & (slots_.size() - 1);
    }
    slots_[s] = std::uint32_t(m_.vertices.size());
    m_.vertices.push_back(p);
    return slots_[s];
  }

 private:
  static constexpr std::uint32_t kEmpty = ~std::uint32_t(0);

  std::size_t slot(const Vec3& p) const {
    std::uint64_t h = std::bit_cast<std::uint64_t>(p.x()) * 0x9e3779b97f4a7c15ULL;
    h = (h ^ (h >> 29) ^ std::bit_cast<std::uint64_t>(p.y())) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 31) ^ std::bit_cast<std::uint64_t>(p.z())) * 0x94d049bb133111ebULL;
    return std::size_t(h ^ (h >> 32)) & (slots_.size() - 1);
  }

  void grow() {
    slots_.assign(slots_.size() * 2, kEmpty);
    for (std::uint32_t v = 0; v < m_.vertices.size(); ++v) {
      std::size_t s = slot(m_.vertices[v]);
      while (slots_[s] != kEmpty) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = v;
    }
  }

  TriMesh& m_;
  std::vector<std::uint32_t> slots_;
};

// ---- reading: formats ------------------------------------------------------------------------

TriMesh read_stl_binary(const std::string& data, const std::string& path) {
  std::uint32_t n;
  std::memcpy(&n, data.data() + 80, 4);
  n = from_little_endian(n);
  TriMesh m;
  m.triangles.reserve(n);
  Welder weld(m, 3 * std::size_t(n));
  const auto f32 = [&](std::size_t at) {
    std::uint32_t bits;
    std::memcpy(&bits, data.data() + at, 4);
    return double(std::bit_cast<float>(from_little_endian(bits)));
  };
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t at = 84 + 50 * std::size_t(t) + 12;  // skip the stored normal
    Triangle tri;
    for (int v = 0; v < 3; ++v) {
      const Vec3 p(f32(at + 12 * v), f32(at + 12 * v + 4), f32(at + 12 * v + 8));
      if (!p.allFinite()) {
        throw_parse(path, 0, "triangle " + std::to_string(t) + " has a non-finite coordinate");
      }
      tri[v] = weld.add(p);
    }
    m.triangles.push_back(tri);
  }
  return m;
}

void expect_word(Tokens& t, std::string_view word, const std::string& path) {
  const std::string_view tok = t.any();
  if (!is_word(tok, word)) {
    throw_parse(path, t.line(), "expected '" + std::string(word) + "', found " + shown(tok));
  }
}

TriMesh read_stl_ascii(const std::string& data, const std::string& path) {
  TriMesh m;
  Welder weld(m, data.size() / 80);  // about 250 bytes of text per facet
  Tokens t(data, false);
  expect_word(t, "solid", path);
  t.next_line();  // the solid's name, if any
  for (;;) {
    if (t.at_end()) throw_parse(path, t.line(), "missing 'endsolid'");
    const std::string_view word = t.any();
    if (is_word(word, "endsolid")) {
      t.next_line();
      if (t.at_end()) break;
      expect_word(t, "solid", path);  // several solids in one file
      t.next_line();
      continue;
    }
    if (!is_word(word, "facet"))
      throw_parse(path, t.line(), "expected 'facet', found " + shown(word));
    t.next_line();  // the normal: recomputed from the winding anyway
    expect_word(t, "outer", path);
    expect_word(t, "loop", path);
    Triangle tri;
    for (int v = 0; v < 3; ++v) {
      expect_word(t, "vertex", path);
      tri[v] = weld.add(read_point(t, path, true));
    }
    expect_word(t, "endloop", path);
    expect_word(t, "endfacet", path);
    m.triangles.push_back(tri);
  }
  return m;
}

// Fan-triangulates one polygon face given by vertex indices.
void add_polygon(TriMesh& m, const std::vector<std::uint32_t>& face) {
  for (std::size_t i = 1; i + 1 < face.size(); ++i) {
    m.triangles.push_back({face[0], face[i], face[i + 1]});
  }
}

TriMesh read_obj(const std::string& data, const std::string& path) {
  TriMesh m;
  Tokens t(data, true);
  std::vector<std::uint32_t> face;
  // Positive indices may point forward in principle; they are checked once all are read.
  std::size_t worst = 0, worst_line = 0;
  while (!t.at_end()) {
    const std::string_view word = t.on_line();
    if (word == "v") {
      m.vertices.push_back(read_point(t, path, true));
    } else if (word == "f") {
      face.clear();
      for (std::string_view tok = t.on_line(); !tok.empty(); tok = t.on_line()) {
        long long idx = 0;
        const std::string_view head = tok.substr(0, tok.find('/'));
        if (!parse_integer(head, idx) || idx == 0) {
          throw_parse(path, t.line(), "expected a vertex index, found " + shown(tok));
        }
        if (idx < 0) idx += (long long)m.vertices.size() + 1;  // relative to the last vertex
        if (idx < 1 || idx > (long long)std::numeric_limits<std::uint32_t>::max()) {
          throw_parse(path, t.line(), "vertex index " + std::string(head) + " is out of range");
        }
        if (std::size_t(idx) > worst) {
          worst = std::size_t(idx);
          worst_line = t.line();
        }
        face.push_back(std::uint32_t(idx - 1));
      }
      if (face.size() < 3) throw_parse(path, t.line(), "a face needs at least 3 vertices");
      add_polygon(m, face);
    }
    // Normals, texture coordinates, groups and materials carry nothing a TriMesh keeps.
    t.next_line();
  }
  if (worst > m.vertices.size()) {
    throw_parse(path, worst_line,
                "vertex index " + std::to_string(worst) + " is out of range; the file has " +
                    std::to_string(m.vertices.size()) + " vertices");
  }
  return m;
}

std::size_t read_count(Tokens& t, const std::string& path, const char* what) {
  const std::string_view tok = t.on_line();
  long long v = 0;
  if (!parse_integer(tok, v) || v < 0 || v > (long long)std::numeric_limits<std::uint32_t>::max()) {
    throw_parse(path, t.line(), std::string("expected the ") + what + ", found " + shown(tok));
  }
  return std::size_t(v);
}

TriMesh read_off(const std::string& data, const std::string& path) {
  TriMesh m;
  Tokens t(data, true);
  t.at_end();
  const std::string_view head = t.on_line();
  if (!ends_with(head, "OFF")) throw_parse(path, t.line(), "expected 'OFF', found " + shown(head));
  // The counts may follow "OFF" on its own line or on the next.
  std::string_view tok = t.on_line();
  if (tok.empty()) {
    t.next_line();
    if (t.at_end()) throw_parse(path, t.line(), "missing the vertex and face counts");
    tok = t.on_line();
  }
  long long count = 0;
  if (!parse_integer(tok, count) || count < 0 ||
      count > (long long)std::numeric_limits<std::uint32_t>::max()) {
    throw_parse(path, t.line(), "expected the vertex count, found " + shown(tok));
  }
  const std::size_t nv = std::size_t(count);
  const std::size_t nf = read_count(t, path, "face count");
  t.next_line();
  m.vertices.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    if (t.at_end()) throw_parse(path, t.line(), "the file ends before vertex " + std::to_string(i));
    m.vertices.push_back(read_point(t, path, true));  // colours after x y z are ignored
    t.next_line();
  }
  std::vector<std::uint32_t> face;
  for (std::size_t f = 0; f < nf; ++f) {
    if (t.at_end()) throw_parse(path, t.line(), "the file ends before face " + std::to_string(f));
    const std::size_t k = read_count(t, path, "face's vertex count");
    if (k < 3) throw_parse(path, t.line(), "a face needs at least 3 vertices");
    face.clear();
    for (std::size_t i = 0; i < k; ++i) {
      const std::string_view tok = t.on_line();
      long long idx = 0;
      if (!parse_integer(tok, idx) || idx < 0 || std::size_t(idx) >= nv) {
        throw_parse(
            path, t.line(),
            "expected a vertex index below " + std::to_string(nv) + ", found " + shown(tok));
      }
      face.push_back(std::uint32_t(idx));
    }
    add_polygon(m, face);
    t.next_line();
  }
  return m;
}

// PLY: the header's elements and properties drive the body, ASCII or binary.
enum class PlyType { None, I8, U8, I16, U16, I32, U32, F32, F64 };

// Both spellings of the PLY spec (char / int8, ...), looked up once per property.
PlyType ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType::I8;
  if (t == "uchar" || t == "uint8") return PlyType::U8;
  if (t == "short" || t == "int16") return PlyType::I16;
  if (t == "ushort" || t == "uint16") return PlyType::U16;
  if (t == "int" || t == "int32") return PlyType::I32;
  if (t == "uint" || t == "uint32") return PlyType::U32;
  if (t == "float" || t == "float32") return PlyType::F32;
  if (t == "double" || t == "float64") return PlyType::F64;
  return PlyType::None;
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::I8:
    case PlyType::U8:
      return 1;
    case PlyType::I16:
    case PlyType::U16:
      return 2;
    case PlyType::I32:
    case PlyType::U32:
    case PlyType::F32:
      return 4;
    case PlyType::F64:
      return 8;
    case PlyType::None:
      break;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::None;        // scalar type, or the item type of a list
  PlyType count_type = PlyType::None;  // None unless a list
  bool is_list() const { return count_type != PlyType::None; }
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> props;
};

class PlyBody {
 public:
  PlyBody(const std::string& data, std::size_t start, int format, std::size_t header_lines,
          const std::string& path)
      : data_(data), path_(path), format_(format), pos_(start), tokens_(data, false) {
    if (format_ == 0) {
      tokens_ = Tokens(std::string_view(data).substr(start), false);
      line_base_ = header_lines;
    }
  }

  double scalar(PlyType type) {
    if (format_ == 0) {
      const std::string_view tok = tokens_.any();
      double v = 0;
      if (!parse_double(tok, v)) {
        throw_parse(path_, line_base_ + tokens_.line(), "expected a number, found " + shown(tok));
      }
      return v;
    }
    const int n = ply_size(type);
    if (pos_ + n > data_.size()) throw_parse(path_, 0, "the binary data ends early");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool big = format_ == 2;
    if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    return decode(type, b);
  }
  std::size_t line() const { return format_ == 0 ? line_base_ + tokens_.line() : 0; }

 private:
  static double decode(PlyType type, const unsigned char* b) {
    const auto get = [&](auto v) {
      std::memcpy(&v, b, sizeof v);
      return double(v);
    };
    switch (type) {
      case PlyType::I8:
        return get(std::int8_t());
      case PlyType::U8:
        return get(std::uint8_t());
      case PlyType::I16:
        return get(std::int16_t());
      case PlyType::U16:
        return get(std::uint16_t());
      case PlyType::I32:
        return get(std::int32_t());
      case PlyType::U32:
        return get(std::uint32_t());
      case PlyType::F32:
        return get(float());
      case PlyType::F64:
      case PlyType::None:
        break;
    }
    return get(double());
  }

  const std::string& data_;
  const std::string& path_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  std::size_t pos_;
  Tokens tokens_;
  std::size_t line_base_ = 0;
};

TriMesh read_ply(const std::string& data, const std::string& path) {
  Tokens t(data, false);
  if (t.on_line() != "ply") throw_parse(path, 1, "expected 'ply'");
  t.next_line();
  int format = -1;
  std::vector<PlyElement> elements;
  for (;;) {
    if (t.at_end()) throw_parse(path, t.line(), "missing 'end_header'");
    const std::string_view word = t.on_line();
    if (word == "end_header") break;
    if (word == "format") {
      const std::string_view f = t.on_line();
      if (f == "ascii") {
        format = 0;
      } else if (f == "binary_little_endian") {
        format = 1;
      } else if (f == "binary_big_endian") {
        format = 2;
      } else {
        throw_parse(path, t.line(), "unknown PLY format " + shown(f));
      }
    } else if (word == "element") {
      PlyElement e;
      e.name = std::string(t.on_line());
      long long n = 0;
      const std::string_view tok = t.on_line();
      if (!parse_integer(tok, n) || n < 0) {
        throw_parse(path, t.line(), "expected an element count, found " + shown(tok));
      }
      e.count = std::size_t(n);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw_parse(path, t.line(), "a property before any element");
      PlyProperty p;
      std::string_view type = t.on_line();
      if (type == "list") {
        const std::string_view count = t.on_line();
        p.count_type = ply_type(count);
        if (!p.is_list()) throw_parse(path, t.line(), "unknown PLY type " + shown(count));
        type = t.on_line();
      }
      p.type = ply_type(type);
      if (p.type == PlyType::None) throw_parse(path, t.line(), "unknown PLY type " + shown(type));
      p.name = std::string(t.on_line());
      elements.back().props.push_back(p);
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      throw_parse(path, t.line(), "unknown PLY header keyword " + shown(word));
    }
    t.next_line();
  }
  if (format < 0) throw_parse(path, t.line(), "missing the 'format' line");
  const std::size_t header_lines = t.line();
  t.next_line();
  PlyBody body(data, t.offset(), format, header_lines, path);

  TriMesh m;
  std::vector<std::uint32_t> face;
  std::size_t vertex_count = 0;
  bool have_vertices = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int list = -1;
    for (std::size_t i = 0; i < e.props.size(); ++i) {
      const PlyProperty& p = e.props[i];
      if (!p.is_list() && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z') {
        xyz[p.name[0] - 'x'] = int(i);
      }
      if (p.is_list() && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        list = int(i);
      }
    }
    if (is_vertex) {
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
        throw_parse(path, header_lines, "the vertex element lacks an x, y or z property");
      }
      vertex_count = e.count;
      have_vertices = true;
      m.vertices.reserve(e.count);
    }
    if (is_face && list < 0) {
      throw_parse(path, header_lines, "the face element lacks a vertex_indices list");
    }
    for (std::size_t r = 0; r < e.count; ++r) {
      Vec3 p = Vec3::Zero();
      for (std::size_t i = 0; i < e.props.size(); ++i) {
        const PlyProperty& prop = e.props[i];
        if (!prop.is_list()) {
          const double v = body.scalar(prop.type);
          for (int a = 0; a < 3; ++a) {
            if (xyz[a] == int(i)) p[a] = v;
          }
          continue;
        }
        const double k = body.scalar(prop.count_type);
        if (k < 0 || k != std::floor(k)) throw_parse(path, body.line(), "bad list length");
        const bool keep = is_face && int(i) == list;
        if (keep) face.clear();
        for (std::size_t j = 0; j < std::size_t(k); ++j) {
          const double v = body.scalar(prop.type);
          if (!keep) continue;
          if (!have_vertices || v < 0 || v >= double(vertex_count) || v != std::floor(v)) {
            throw_parse(path, body.line(),
                        "face " + std::to_string(r) + ": vertex index " + format_number(v) +
                            " is out of range");
          }
          face.push_back(std::uint32_t(v));
        }
        if (keep) {
          if (face.size() < 3) {
            throw_parse(path, body.line(),
                        "face " + std::to_string(r) + " has fewer than 3 vertices");
          }
          add_polygon(m, face);
        }
      }
      if (is_vertex) m.vertices.push_back(p);
    }
  }
  return m;
}

}  // namespace

MeshFormat format_from_path(const std::string& path) {
  const std::string p = lower(std::filesystem::path(path).filename().string());
  if (ends_with(p, ".ascii.stl")) return MeshFormat::StlAscii;
  if (ends_with(p, ".stl")) return MeshFormat::StlBinary;
  if (ends_with(p, ".obj")) return MeshFormat::Obj;
  if (ends_with(p, ".off")) return MeshFormat::Off;
  if (ends_with(p, ".ply")) return MeshFormat::Ply;
  const std::string ext = std::filesystem::path(path).extension().string();
  throw Error(ErrorCode::InvalidParameter, path,
              "unsupported mesh file extension '" + ext + "' of '" + path +
                  "'; supported: .stl, .ascii.stl, .obj, .off, .ply");
}

void write_mesh(const std::string& path, const TriMesh& mesh, MeshFormat format) {
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) {
      if (v >= mesh.vertices.size()) {
        throw Error(ErrorCode::InvalidParameter, path,
                    "cannot write '" + path + "': triangle index " + std::to_string(v) +
                        " is past the " + std::to_string(mesh.vertices.size()) + " vertices");
      }
    }
  }
  // The temporary sits in the target's folder, so the final rename cannot cross filesystems.
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw_io(path, "write", errno);
  try {
    // mkstemp makes the file private; an existing target keeps its mode, a new one gets 0644.
    struct stat st {};
    const mode_t mode = ::stat(path.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0644;
    ::fchmod(fd, mode);
    Sink sink(fd, path);
    switch (format) {
      case MeshFormat::StlBinary:
        write_stl_binary(sink, mesh, path);
        break;
      case MeshFormat::StlAscii:
        write_stl_ascii(sink, mesh);
        break;
      case MeshFormat::Obj:
        write_obj(sink, mesh);
        break;
      case MeshFormat::Off:
        write_off(sink, mesh);
        break;
      case MeshFormat::Ply:
        write_ply(sink, mesh);
        break;
    }
    sink.flush();
    if (::close(fd) != 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      throw_io(path, "write", err);
    }
  } catch (...) {
    // close() may already have run (and failed); closing again is harmless then.
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw Error(ErrorCode::Io, path, "cannot write '" + path + "': " + ec.message());
  }
}

TriMesh read_mesh(const std::string& path) {
  const std::string data = read_file(path);
  std::string ext;
  try {
    switch (format_from_path(path)) {
      case MeshFormat::StlBinary:
      case MeshFormat::StlAscii:
        ext = "stl";
        break;
      case MeshFormat::Obj:
        ext = "obj";
        break;
      case MeshFormat::Off:
        ext = "off";
        break;
      case MeshFormat::Ply:
        ext = "ply";
        break;
    }
  } catch (const Error&) {
    // An unknown extension: recognise the content instead.
    if (data.compare(0, 3, "ply") == 0) {
      ext = "ply";
    } else if (data.find("OFF") < 16) {
      ext = "off";
    } else {
      ext = "stl";
    }
  }
  if (ext == "obj") return read_obj(data, path);
  if (ext == "off") return read_off(data, path);
  if (ext == "ply") return read_ply(data, path);
  // Binary STL has an exact size; a binary header may itself start with "solid".
  if (data.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    n = from_little_endian(n);
    if (data.size() == 84 + 50 * std::size_t(n)) return read_stl_binary(data, path);
  }
  const std::size_t first = data.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && lower(data.substr(first, 5)) == "solid") {
    return read_stl_ascii(data, path);
  }
  throw_parse(path, 1,
              "not an STL file: neither ASCII ('solid ...') nor binary (84 + 50 bytes per "
              "triangle; the file has " +
                  std::to_string(data.size()) + " bytes)");
}

}  // namespace frep::mesh
