// SPDX-License-Identifier: MIT
// Volume balancing of a tolerance mesh. Private to the mesh layer.
#pragma once

#include <atomic>
#include <memory>

#include "frep/field/tape.hpp"
#include "frep/geometry.hpp"
#include "frep/mesh/tri_mesh.hpp"

namespace frep::mesh::detail {

// A mesh whose vertices lie on the surface has its faces' chords all on one side of a convex
// face (inside) and of a concave one (outside), so it holds less volume than the solid by about
// the mean sag times the area: 1 % on a thin blade decimated within 1/2000 of its size. Each
// vertex off a crease (its triangles' normals within 35 degrees of their mean) moves along that
// mean normal by the mean signed distance of its triangles from the surface (|F| / |grad F| at the
// edge midpoints, area-weighted), which cancels the sag to first order: the volume
// comes out within a few hundredths of a percent and the largest deviation falls (the centroid
// sag shrinks by the move, the vertices leave the surface by less). A crease vertex moves by the
// least-squares fit of its curved faces' sags, only in the directions its exact flat faces leave
// free (crease_move() in the .cpp), so corners between flat faces, and points on the faces of a
// non-empty `region` (caps of a clipped solid), stay put, as do vertices whose move would be
// under 1e-8 mm (a flat face stays flat). No vertex moves further
// than would take a face of its own (measured on the lattice of tenths of its edges) more than
// `limit` from the surface: on a saddle, where a face's chord lies outside and its neighbours'
// inside, the full move took a torus 1.2 x its tolerance off. With `as_float`
// the result is rounded to float; moves that make triangles sharing a corner cross are taken
// back. Returns the mesh with the moves; the caller checks it whole (validity, deviation) and
// keeps whichever it trusts.
TriMesh balance_volume(const TriMesh& mesh, const std::shared_ptr<const field::Tape>& tape,
                       const Box3& region, double limit, unsigned threads,
                       const std::atomic<bool>* cancel, bool as_float);

}  // namespace frep::mesh::detail
