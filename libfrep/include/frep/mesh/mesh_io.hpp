// SPDX-License-Identifier: MIT
// Mesh files: STL (binary and ASCII), OBJ, OFF, PLY, chosen from the file's extension.
#pragma once

#include <string>

#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh {

enum class MeshFormat { StlBinary, StlAscii, Obj, Off, Ply };

/// The format of `path` from its extension (.stl is binary STL); throws Error(InvalidParameter)
/// naming the extension and the supported ones.
MeshFormat format_from_path(const std::string& path);

/// Writes `mesh` to `path` through a temporary file in the same folder renamed at the end, so a
/// failed write never leaves a partial file. Throws Error(Io) naming the path.
void write_mesh(const std::string& path, const TriMesh& mesh, MeshFormat format);
inline void write_mesh(const std::string& path, const TriMesh& mesh) {
  write_mesh(path, mesh, format_from_path(path));
}

/// Reads any supported format (binary or ASCII STL detected from the content); STL vertices are
/// welded by exact position. Throws Error(Io or Parse) naming the path (and line).
TriMesh read_mesh(const std::string& path);

}  // namespace frep::mesh
