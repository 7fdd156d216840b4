// SPDX-License-Identifier: MIT
// The checks every part's parameters go through, and the union of a part's bodies.
#include "frep/parts/part.hpp"

#include <cmath>

#include "frep/error.hpp"
#include "frep/model/booleans.hpp"

namespace frep::parts {
namespace {

std::string range_text(const Parameter& p) {
  return "[" + format_number(p.lo) + ", " + format_number(p.hi) + "]" +
         (p.integer ? " (a whole number)" : "");
}

}  // namespace

Values complete(const Part& part, const Values& values) {
  for (const auto& [name, value] : values) {
    bool known = false;
    for (const Parameter& p : part.params) known |= p.name == name;
    if (known) continue;
    std::string valid;
    for (const Parameter& p : part.params) valid += (valid.empty() ? "" : ", ") + p.name;
    throw Error(ErrorCode::InvalidParameter, name,
                "part " + part.name + " has no parameter '" + name +
                    "'; valid: " + (valid.empty() ? std::string("none") : valid));
  }
  Values full;
  for (const Parameter& p : part.params) {
    const auto it = values.find(p.name);
    const double v = it != values.end() ? it->second : p.default_value;
    const bool whole = !p.integer || std::floor(v) == v;
    if (!(v >= p.lo && v <= p.hi) || !whole)
      throw_out_of_range("part " + part.name, p.name, v, range_text(p));
    full[p.name] = v;
  }
  return full;
}

std::vector<Body> build(const Part& part, const Values& values) {
  std::vector<Body> bodies = part.make(complete(part, values));
  if (bodies.empty())
    throw Error(ErrorCode::InvalidParameter, part.name, "part " + part.name + " built no body");
  return bodies;
}

model::Shape unite(const std::vector<Body>& bodies) {
  if (bodies.empty())
    throw Error(ErrorCode::InvalidParameter, "bodies", "unite: no bodies to unite");
  if (bodies.size() == 1) return bodies.front().shape;
  std::vector<model::Shape> shapes;
  for (const Body& b : bodies) shapes.push_back(b.shape);
  return model::unite(shapes);
}

}  // namespace frep::parts
