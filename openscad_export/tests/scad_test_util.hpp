// SPDX-License-Identifier: MIT
// What the OpenSCAD tests share: running a program, a scratch folder, frep's own measure of a
// body to compare a render with.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "frep/mesh/mass_properties.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model/shape.hpp"
#include "frep/parts/material.hpp"

namespace frep::test {

/// A program's exit status, everything it printed (stdout and stderr), and its wall time.
struct Run {
  int status = -1;
  std::string output;
  double seconds = 0;
};

/// Runs `command` through /bin/sh with stderr folded into stdout.
inline Run run(const std::string& command) {
  Run r;
  const auto start = std::chrono::steady_clock::now();
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int w = ::pclose(p);
  r.status = WIFEXITED(w) ? WEXITSTATUS(w) : -1;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

/// A fresh folder under the temporary directory, removed with the object.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    static int serial = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("frep_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(serial++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A material that only names a colour.
inline parts::Material colored(const std::string& name, std::array<double, 3> rgb) {
  parts::Material m;
  m.name = name;
  m.color = rgb;
  return m;
}

/// frep's own volume and box of a body: its field meshed finely (cell 1/200 of its size).
struct Reference {
  double volume = 0;
  Box3 box;
};

inline Reference reference(const model::Shape& s, double size) {
  mesh::MeshOptions o;
  o.resolution = size / 200;
  const mesh::TriMesh m = mesh::mesh_shape(s, o);
  return {mesh::mass_properties(m).volume, mesh::bounding_box(m)};
}

}  // namespace frep::test
