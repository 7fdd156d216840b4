// SPDX-License-Identifier: MIT
// The `frep` command-line program: export a model to a mesh file, list samples, check meshes.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frep/error.hpp"
#include "frep/field/bounds.hpp"
#include "frep/mesh/mesh_io.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/mesh/tri_mesh.hpp"
#include "frep/parts/samples.hpp"

namespace {

constexpr int kFailure = 1;      // the job itself failed
constexpr int kUsage = 2;        // the command line is wrong
constexpr int kCancelled = 130;  // interrupted, as shells report SIGINT

constexpr const char* kMainHelp =
    "usage: frep <command> [options]\n"
    "\n"
    "Function-based (F-rep) solids of mechanical parts.\n"
    "\n"
    "commands:\n"
    "  export <model> -o <file>  mesh a model and write it as .stl, .ascii.stl, .obj, .off or "
    ".ply\n"
    "  samples                   list the built-in sample models\n"
    "  check <mesh file>         report a mesh's size, volume and whether it is closed\n"
    "\n"
    "Run 'frep <command> --help' for the options of a command.\n";

constexpr const char* kExportHelp =
    "usage: frep export <model> -o <file> [--resolution MM] [--threads N] [--progress]\n"
    "\n"
    "Meshes <model> (a built-in sample name, see 'frep samples') into a closed, outward-oriented\n"
    "triangle mesh and writes it; the format follows the extension: .stl (binary), .ascii.stl,\n"
    ".obj, .off, .ply. A failed run never leaves a partial file.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE    the mesh file to write (required)\n"
    "  --resolution MM      grid cell size in mm, > 0 (default: 1/100 of the model's largest "
    "side)\n"
    "  --threads N          worker threads, >= 1 (default: every core)\n"
    "  --progress           show progress on stderr even when it is not a terminal\n"
    "  -h, --help           show this help\n";

constexpr const char* kSamplesHelp =
    "usage: frep samples\n"
    "\n"
    "Lists the built-in sample models (the paper's examples), one per line: name, description.\n";

constexpr const char* kCheckHelp =
    "usage: frep check <mesh file>\n"
    "\n"
    "Reads a mesh (.stl, .obj, .off, .ply) and prints its triangle count, volume, bounding box "
    "and\n"
    "edge topology. Exits with 1 when the mesh is not closed.\n";

// A command-line mistake: reported with exit code 2.
struct UsageError {
  std::string message;
};

std::atomic<bool> g_cancel{false};

extern "C" void on_interrupt(int) {
  g_cancel.store(true);
}

std::string format_g(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v == 0 ? 0.0 : v);
  return buf;
}

std::string box_text(const frep::Box3& b) {
  if (b.is_empty()) return "[]";
  // Rounding noise around 0 (1e-16 beside a 15 mm part) reads as 0.
  const double scale = std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
  const auto c = [&](double v) { return format_g(std::abs(v) < 1e-9 * scale ? 0.0 : v); };
  return "[" + c(b.lo.x()) + " " + c(b.lo.y()) + " " + c(b.lo.z()) + "]..[" + c(b.hi.x()) + " " +
         c(b.hi.y()) + " " + c(b.hi.z()) + "]";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

const frep::parts::Sample& find_model(const std::string& name) {
  if (const auto* s = frep::parts::find_sample(name)) return *s;
  if (name.size() > 5 && name.ends_with(".frep")) {
    throw frep::Error(frep::ErrorCode::Unsupported, name,
                      "cannot load '" + name +
                          "': .frep files are not supported yet; use a "
                          "built-in sample (see 'frep samples')");
  }
  const frep::parts::Sample* best = nullptr;
  std::size_t best_d = 0;
  std::string names;
  for (const auto& s : frep::parts::samples()) {
    const std::size_t d = edit_distance(name, s.name);
    if (!best || d < best_d) {
      best = &s;
      best_d = d;
    }
    names += (names.empty() ? "" : ", ") + std::string(s.name);
  }
  // Close enough to be a typo: suggest it; otherwise list them all.
  if (best && best_d <= std::max<std::size_t>(2, name.size() / 3)) {
    throw UsageError{"unknown model '" + name + "'; did you mean '" + std::string(best->name) +
                     "'? (see 'frep samples')"};
  }
  throw UsageError{"unknown model '" + name + "'; valid: " + names};
}

double parse_resolution(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v <= 0) {
    throw UsageError{"--resolution '" + text + "' is not valid; valid: a length in mm > 0"};
  }
  return v;
}

int parse_threads(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < 1 || v > 1024) {
    throw UsageError{"--threads '" + text + "' is not valid; valid: an integer from 1 to 1024"};
  }
  return int(v);
}

// Reads the value of an option given as "--name value" or "--name=value".
class Args {
 public:
  Args(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}

  bool done() const { return i_ >= args_.size(); }
  const std::string& peek() const { return args_[i_]; }
  std::string next() { return args_[i_++]; }

  /// True when the current argument is `name` (or `name=...`); consumes it and its value.
  bool option(std::string_view name, std::string& value, std::string_view alias = {}) {
    const std::string& a = args_[i_];
    for (std::string_view n : {name, alias}) {
      if (n.empty()) continue;
      if (a == n) {
        if (i_ + 1 >= args_.size()) throw UsageError{std::string(n) + " needs a value"};
        value = args_[i_ + 1];
        i_ += 2;
        return true;
      }
      if (a.size() > n.size() && a.compare(0, n.size(), n) == 0 && a[n.size()] == '=') {
        value = a.substr(n.size() + 1);
        ++i_;
        return true;
      }
    }
    return false;
  }

 private:
  std::vector<std::string> args_;
  std::size_t i_ = 0;
};

bool is_help(const std::string& a) {
  return a == "-h" || a == "--help";
}

[[noreturn]] void unknown_option(const std::string& command, const std::string& a) {
  throw UsageError{"unknown option '" + a + "' for '" + command + "'; see 'frep " + command +
                   " --help'"};
}

// Shows the fraction done on one rewritten line (a terminal) or a line per 10% (a log).
class Progress {
 public:
  Progress(bool enabled, bool terminal) : enabled_(enabled), terminal_(terminal) {}

  void operator()(double f) {
    if (!enabled_) return;
    const int percent = int(f * 100);
    if (terminal_) {
      if (percent == last_) return;
      std::fprintf(stderr, "\rfrep: meshing %3d%%", percent);
    } else {
      if (percent / 10 == last_ / 10) return;
      std::fprintf(stderr, "frep: meshing %d%%\n", percent / 10 * 10);
    }
    std::fflush(stderr);
    last_ = percent;
  }
  void finish() {
    if (enabled_ && terminal_ && last_ >= 0) std::fputs("\r\033[K", stderr);
  }

 private:
  bool enabled_, terminal_;
  int last_ = -1;
};

int run_export(Args& args) {
  std::optional<std::string> model, output;
  double resolution = 0;
  int threads = 0;
  bool progress_flag = false;
  while (!args.done()) {
    std::string v;
    if (is_help(args.peek())) {
      std::fputs(kExportHelp, stdout);
      return 0;
    }
    if (args.option("--output", v, "-o")) {
      output = v;
    } else if (args.option("--resolution", v)) {
      resolution = parse_resolution(v);
    } else if (args.option("--threads", v)) {
      threads = parse_threads(v);
    } else if (args.peek() == "--progress") {
      progress_flag = true;
      args.next();
    } else if (args.peek().size() > 1 && args.peek()[0] == '-') {
      unknown_option("export", args.peek());
    } else if (!model) {
      model = args.next();
    } else {
      throw UsageError{"export takes one model, got '" + *model + "' and '" + args.peek() + "'"};
    }
  }
  if (!model) throw UsageError{"export needs a model; see 'frep export --help'"};
  if (!output) throw UsageError{"export needs an output file: -o <file>; see 'frep export --help'"};
  const frep::parts::Sample& sample = find_model(*model);
  frep::mesh::MeshFormat format;
  try {
    format = frep::mesh::format_from_path(*output);
  } catch (const frep::Error& e) {
    throw UsageError{e.what()};
  }
  // Fail before the long part when the file cannot be written there anyway.
  const std::filesystem::path parent = std::filesystem::absolute(*output).parent_path();
  if (!std::filesystem::is_directory(parent)) {
    throw frep::Error(frep::ErrorCode::Io, *output,
                      "cannot write '" + *output + "': no folder '" + parent.string() + "'");
  }

  const auto start = std::chrono::steady_clock::now();
  const frep::Shape shape = sample.build();
  Progress progress(progress_flag || ::isatty(STDERR_FILENO), ::isatty(STDERR_FILENO));
  frep::mesh::MeshOptions options;
  options.resolution = resolution;
  options.threads = threads;
  options.cancel = &g_cancel;
  options.progress = [&](double f) { progress(f); };
  frep::mesh::TriMesh mesh;
  try {
    mesh = frep::mesh::mesh_shape(shape, options);
  } catch (...) {
    progress.finish();
    throw;
  }
  progress.finish();
  frep::mesh::write_mesh(*output, mesh, format);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %s: %zu triangles, volume %s mm3, bbox %s, %.2f s\n", output->c_str(),
              mesh.triangles.size(), format_g(frep::mesh::signed_volume(mesh)).c_str(),
              box_text(frep::mesh::bounding_box(mesh)).c_str(), seconds);
  return 0;
}

int run_samples(Args& args) {
  while (!args.done()) {
    if (is_help(args.peek())) {
      std::fputs(kSamplesHelp, stdout);
      return 0;
    }
    throw UsageError{"samples takes no arguments, got '" + args.peek() + "'"};
  }
  std::size_t width = 0;
  for (const auto& s : frep::parts::samples()) width = std::max(width, s.name.size());
  for (const auto& s : frep::parts::samples()) {
    std::printf("%-*.*s  %.*s\n", int(width), int(s.name.size()), s.name.data(),
                int(s.description.size()), s.description.data());
  }
  return 0;
}

int run_check(Args& args) {
  std::optional<std::string> file;
  while (!args.done()) {
    if (is_help(args.peek())) {
      std::fputs(kCheckHelp, stdout);
      return 0;
    }
    if (args.peek().size() > 1 && args.peek()[0] == '-') unknown_option("check", args.peek());
    if (file)
      throw UsageError{"check takes one file, got '" + *file + "' and '" + args.peek() + "'"};
    file = args.next();
  }
  if (!file) throw UsageError{"check needs a mesh file; see 'frep check --help'"};
  const frep::mesh::TriMesh mesh = frep::mesh::read_mesh(*file);
  const frep::mesh::TopologyReport r = frep::mesh::check_topology(mesh);
  std::printf("%s: %zu triangles, %zu vertices, volume %s mm3, area %s mm2, bbox %s\n",
              file->c_str(), mesh.triangles.size(), mesh.vertices.size(),
              format_g(frep::mesh::signed_volume(mesh)).c_str(),
              format_g(frep::mesh::surface_area(mesh)).c_str(),
              box_text(frep::mesh::bounding_box(mesh)).c_str());
  std::printf(
      "closed: %s, oriented: %s (boundary edges %zu, non-manifold edges %zu, misoriented edges "
      "%zu, degenerate triangles %zu)\n",
      r.closed() ? "yes" : "no", r.oriented() ? "yes" : "no", r.boundary_edges, r.nonmanifold_edges,
      r.misoriented_edges, r.degenerate_triangles);
  return r.closed() && !mesh.empty() ? 0 : kFailure;
}

}  // namespace

int main(int argc, char** argv) {
  // Ctrl-C asks the mesher to stop, so the temporary file is cleaned up; a second one kills.
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    if (argc < 2) {
      std::fputs(kMainHelp, stderr);
      return kUsage;
    }
    const std::string command = argv[1];
    Args args(argc, argv, 2);
    if (is_help(command)) {
      std::fputs(kMainHelp, stdout);
      return 0;
    }
    if (command == "export") return run_export(args);
    if (command == "samples") return run_samples(args);
    if (command == "check") return run_check(args);
    throw UsageError{"unknown command '" + command + "'; valid: export, samples, check"};
  } catch (const UsageError& e) {
    std::fprintf(stderr, "frep: %s\n", e.message.c_str());
    return kUsage;
  } catch (const frep::Error& e) {
    std::fprintf(stderr, "frep: %s\n", e.what());
    return e.code() == frep::ErrorCode::Cancelled ? kCancelled : kFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frep: %s\n", e.what());
    return kFailure;
  }
}
