// SPDX-License-Identifier: MIT
// `frep contact <a> [<b>]`: clearance or interference of two models, or of two bodies of one
// model, with the contact points, normal and plane (the paper's ObjCtc).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "frep/error.hpp"
#include "frep/mesh/contact.hpp"
#include "model_source.hpp"

namespace frep::cli {
namespace {

constexpr const char* kContactHelp =
    "usage: frep contact <a> [-p N=V]... [--body NAME] [<b> [-p N=V]... [--body NAME]]\n"
    "                    [--tolerance MM] [--resolution MM] [--threads N] [--json]\n"
    "\n"
    "Measures how two solids in place meet: the least clearance between their surfaces, or,\n"
    "when they overlap, the interference depth (printed as a negative clearance); a point on\n"
    "each surface, the contact normal (from a towards b) and the contact plane through the\n"
    "midpoint of the two points. Lengths are in mm.\n"
    "\n"
    "Each of a and b is a model (a .frep file, a built-in part, a library part); -p and --body\n"
    "apply to the model named last before them. --body picks one body of that model (for\n"
    "example a ball of a bearing), else the model is the union of its bodies. One model with\n"
    "two --body options compares those two bodies:\n"
    "  frep contact ball_bearing --body ball_1 --body inner_race\n"
    "  frep contact ball_bearing -p trade_size=6205 --body ball_2 --body outer_race --json\n"
    "  frep contact rivet plate.frep\n"
    "\n"
    "Method: both solids are meshed near each other; the closest (or deepest) vertex pairs are\n"
    "refined on the exact fields until the segment between the points is normal to both\n"
    "surfaces. 'accuracy' bounds the error of the value found; gaps narrower than about two\n"
    "cells of --resolution may be missed.\n"
    "\n"
    "options:\n"
    "  -p, --param NAME=VALUE  set a parameter of the model before it (repeatable)\n"
    "  --body NAME             use the body NAME of the model before it\n"
    "  --tolerance MM          mesh within MM of the surfaces, adaptively (fewer triangles;\n"
    "                          the same accuracy: the refinement is on the exact fields)\n"
    "  --resolution MM         mesh cell size in mm, > 0 (default: 1/60 of the smaller solid's\n"
    "                          largest side); with --tolerance, the largest cell\n"
    "  --threads N             worker threads, >= 1 (default: every core)\n"
    "  --json                  print one JSON object instead of text\n"
    "  -h, --help              show this help\n";

struct Operand {
  std::string model;
  std::vector<std::string> overrides;
  std::vector<std::string> bodies;
};

struct Solid {
  std::string label;  // "model" or "model:body"
  model::Shape shape;
};

Solid body_of(const exchange::FrepFile& f, const std::string& model, const std::string& body) {
  if (const exchange::Body* b = f.find_body(body)) return {model + ":" + body, b->shape};
  std::string valid;
  for (const auto& b : f.bodies) valid += (valid.empty() ? "" : ", ") + b.name;
  throw UsageError{"--body " + body + ": " + model + " has no such body; valid: " + valid};
}

nlohmann::json vec_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace

int run_contact(Args& args) {
  std::vector<Operand> ops;
  mesh::ContactOptions options;
  bool json = false;
  while (!args.done()) {
    std::string v;
    if (is_help(args.peek())) {
      std::fputs(kContactHelp, stdout);
      return 0;
    }
    if (args.option("--param", v, "-p")) {
      if (ops.empty()) throw UsageError{"-p " + v + " comes before any model"};
      ops.back().overrides.push_back(v);
    } else if (args.option("--body", v)) {
      if (ops.empty()) throw UsageError{"--body " + v + " comes before any model"};
      ops.back().bodies.push_back(v);
    } else if (args.option("--resolution", v)) {
      options.resolution = parse_resolution(v);
    } else if (args.option("--tolerance", v)) {
      options.tolerance = parse_tolerance(v);
    } else if (args.option("--threads", v)) {
      options.threads = parse_threads(v);
    } else if (args.peek() == "--json") {
      json = true;
      args.next();
    } else if (args.peek().size() > 1 && args.peek()[0] == '-') {
      unknown_option("contact", args.peek());
    } else {
      ops.push_back({args.next(), {}, {}});
    }
  }
  if (ops.empty())
    throw UsageError{"contact needs two models or two bodies; see 'frep contact --help'"};
  if (ops.size() > 2)
    throw UsageError{"contact takes two models, got " + std::to_string(ops.size())};
  std::vector<Solid> solids;
  for (const Operand& op : ops) {
    const std::size_t most = ops.size() == 1 ? 2 : 1;
    if (op.bodies.size() > most)
      throw UsageError{
          op.model + " has " + std::to_string(op.bodies.size()) +
          " --body options; valid: " + (most == 2 ? "two with one model" : "one per model")};
    const exchange::FrepFile f = resolve_model(op.model, op.overrides);
    if (op.bodies.empty()) {
      solids.push_back({op.model, f.shape()});
    } else {
      for (const auto& b : op.bodies) solids.push_back(body_of(f, op.model, b));
    }
  }
  if (solids.size() != 2)
    throw UsageError{"contact needs a second solid: another model, or two --body options of " +
                     ops.front().model};
  options.cancel = &g_cancel;
  const mesh::Contact c = mesh::contact(solids[0].shape, solids[1].shape, options);
  const bool overlap = c.interference();
  if (json) {
    nlohmann::json j;
    j["a"] = solids[0].label;
    j["b"] = solids[1].label;
    j["clearance"] = c.clearance;
    j["interference"] = overlap;
    j["point_a"] = vec_json(c.point_a);
    j["point_b"] = vec_json(c.point_b);
    j["normal"] = vec_json(c.normal);
    j["plane"] = {{"normal", vec_json(c.normal)}, {"offset", c.plane_offset}};
    j["accuracy"] = c.accuracy;
    j["resolution"] = c.resolution;
    j["units"] = "mm";
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  const double scale = std::max(c.point_a.cwiseAbs().maxCoeff(), c.point_b.cwiseAbs().maxCoeff());
  std::printf("a            %s\n", solids[0].label.c_str());
  std::printf("b            %s\n", solids[1].label.c_str());
  if (overlap) {
    std::printf("interference %s mm (clearance %s mm)\n", format_g(-c.clearance).c_str(),
                format_g(c.clearance).c_str());
  } else {
    std::printf("clearance    %s mm\n", format_g(c.clearance).c_str());
  }
  std::printf("point on a   %s mm\n", vec_text(c.point_a, scale).c_str());
  std::printf("point on b   %s mm\n", vec_text(c.point_b, scale).c_str());
  std::printf("normal       %s (from a towards b)\n", vec_text(c.normal, 1).c_str());
  std::printf("plane        normal . x = %s mm\n", format_g(c.plane_offset).c_str());
  std::printf("accuracy     %s mm (mesh resolution %s mm)\n", format_g(c.accuracy, 3).c_str(),
              format_g(c.resolution, 3).c_str());
  return 0;
}

}  // namespace frep::cli
