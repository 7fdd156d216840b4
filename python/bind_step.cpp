// SPDX-License-Identifier: MIT
// Python bindings of the BRep lowering and the STEP writer (built only with frep_step).
#include <pybind11/stl.h>

#include <cstdio>

#include "bindings.hpp"
#include "frep/error.hpp"
#include "frep/exchange/brep.hpp"
#include "frep/exchange/step_reader.hpp"
#include "frep/exchange/step_writer.hpp"
#include "job.hpp"

namespace frep::python {
namespace {

using namespace pybind11::literals;

exchange::BrepOptions brep_options(const std::string& mode, std::size_t face_budget,
                                   double resolution, double mesh_error, int threads,
                                   double tolerance) {
  exchange::BrepOptions o;
  o.mesh_tolerance = tolerance;
  o.mode = exchange::parse_brep_mode(mode);
  o.face_budget = face_budget;
  o.mesh_resolution = resolution;
  o.mesh_error = mesh_error;
  o.threads = threads;
  return o;
}

py::dict body_dict(const exchange::BrepBody& b) {
  py::object color = py::none();
  if (b.color) color = py::make_tuple((*b.color)[0], (*b.color)[1], (*b.color)[2]);
  return py::dict("name"_a = b.name, "brep"_a = py::bytes(b.brep).attr("decode")("latin-1"),
                  "exact"_a = b.exact, "mesh_reason"_a = b.mesh_reason, "solids"_a = b.solids,
                  "faces"_a = b.faces, "triangles"_a = b.triangles, "mesh_error"_a = b.mesh_error,
                  "volume"_a = b.volume, "area"_a = b.area, "bbox"_a = box_to_tuple(b.bbox),
                  "color"_a = color);
}

// write_step() as a job: a cancel that comes after its last check removes the file it wrote.
exchange::StepReport step_job(const std::string& path, const std::vector<exchange::Body>& bodies,
                              exchange::StepOptions o, const py::object& progress) {
  return run_job(
      progress,
      [&](JobControl& job) {
        o.brep.cancel = &job.cancel;
        return exchange::write_step(path, bodies, o);
      },
      [&] { std::remove(path.c_str()); });
}

}  // namespace

void export_step(const std::string& path, const std::vector<exchange::Body>& bodies,
                 double resolution, double tolerance, const py::object& progress) {
  exchange::StepOptions o;
  o.brep.mesh_resolution = resolution;
  o.brep.mesh_tolerance = tolerance;
  step_job(path, bodies, o, progress);
}

void bind_step(py::module_& m) {
  m.def(
      "read_step",
      [](const std::string& path) {
        std::vector<exchange::StepPart> parts;
        {
          py::gil_scoped_release nogil;
          parts = exchange::read_step(path);
        }
        py::list out;
        for (const auto& p : parts) {
          py::object color = py::none();
          if (p.color) color = py::make_tuple((*p.color)[0], (*p.color)[1], (*p.color)[2]);
          py::list placement;
          for (double v : p.placement) placement.append(v);
          out.append(py::dict("name"_a = p.name, "path"_a = p.path,
                              "brep"_a = py::bytes(p.brep).attr("decode")("latin-1"),
                              "placement"_a = placement, "color"_a = color,
                              "material"_a = p.material));
        }
        return out;
      },
      "path"_a,
      R"(The part instances of a STEP file, read with OpenCASCADE's XDE reader: a list of dicts
with name (the product's), path (the assemblies above it, "/"-separated), brep (OCCT BREP
text in the part's own coordinates), placement (row-major 3x4: rotation | translation, mm),
color (sRGB tuple or None) and material (AP242 material name or ""). Raises ValueError when
the file does not read.)");
  m.def(
      "to_brep",
      [](const py::object& model, const std::string& mode, std::size_t face_budget,
         double resolution, double mesh_error, int threads, double tolerance,
         const py::object& progress) {
        const auto bodies = bodies_of(model, "shape");
        auto o = brep_options(mode, face_budget, resolution, mesh_error, threads, tolerance);
        // The BRep lowering reports no fraction; the job still watches the callable and Ctrl-C.
        const std::vector<exchange::BrepBody> out = run_job(progress, [&](JobControl& job) {
          o.cancel = &job.cancel;
          return exchange::to_brep(bodies, o);
        });
        py::list result;
        for (const auto& b : out) result.append(body_dict(b));
        return result;
      },
      "model"_a, "mode"_a = "auto", "face_budget"_a = exchange::BrepOptions{}.face_budget,
      "resolution"_a = 0.0, "mesh_error"_a = 0.0, "threads"_a = 0, "tolerance"_a = 0.0,
      "progress"_a = py::none(),
      R"(The BRep of every body of `model` (a Shape, Body, list or FrepFile), as dicts: name,
brep (OCCT BREP text: FreeCAD reads it with Part.Shape().importBrepFromString), exact, mesh_reason,
solids, faces, triangles, mesh_error (mm), volume (mm^3), area (mm^2), bbox, color.
mode: 'exact' (refuse non-analytic bodies), 'mesh' or 'auto' (exact where analytic).
face_budget: most planar faces of the mesh-based parts in total; tolerance: > 0 meshes them
within that many mm of the true surface (mesh_to_tolerance; resolution then caps the cell);
else resolution: mesher cell size in mm (<= 0: automatic) and mesh_error: decimation
tolerance in mm (<= 0: 1/1000 of the part's size).
Raises ValueError over the face budget, RuntimeError when the lowering fails.
progress: None or a callable(fraction) as in export(); returning False or raising stops the
job (frep.Cancelled), as does Ctrl-C (KeyboardInterrupt).)");
  m.def(
      "brep_string",
      [](const model::Shape& s, const std::string& mode, std::size_t face_budget, double resolution,
         double tolerance) {
        const auto o = brep_options(mode, face_budget, resolution, 0, 0, tolerance);
        std::string text;
        {
          py::gil_scoped_release nogil;
          text = exchange::brep_string(s, o);
        }
        return text;
      },
      "shape"_a, "mode"_a = "auto", "face_budget"_a = exchange::BrepOptions{}.face_budget,
      "resolution"_a = 0.0, "tolerance"_a = 0.0,
      "The OCCT BREP text of one shape (see to_brep for the options and failures).");
  m.def("first_non_exact", &exchange::first_non_exact, "shape"_a,
        "The kind name of the first node without an exact BRep lowering (e.g. 'round_union'), "
        "or None when the whole shape lowers exactly.");
  m.def(
      "write_step",
      [](const std::string& path, const py::object& model, const std::string& schema,
         const std::string& mode, std::size_t face_budget, double resolution,
         const std::string& name, double tolerance, const py::object& progress) {
        exchange::StepOptions o;
        o.schema = exchange::parse_step_schema(schema);
        o.brep = brep_options(mode, face_budget, resolution, 0, 0, tolerance);
        o.name = name;
        const auto bodies = bodies_of(model, "model");
        const exchange::StepReport r = step_job(path, bodies, o, progress);
        py::list bs;
        for (const auto& b : r.bodies) bs.append(body_dict(b));
        return py::dict("bodies"_a = bs, "bytes"_a = r.bytes, "seconds"_a = r.seconds);
      },
      "path"_a, "model"_a, "schema"_a = "ap214", "mode"_a = "auto",
      "face_budget"_a = exchange::BrepOptions{}.face_budget, "resolution"_a = 0.0, "name"_a = "",
      "tolerance"_a = 0.0, "progress"_a = py::none(),
      R"(Writes `model` to a STEP file (one named, coloured product per body; an assembly of
several), never leaving a partial file. schema: 'ap214' or 'ap242'; mode, face_budget,
resolution, tolerance as in to_brep. Returns a report dict: bodies (without BREP text), bytes, seconds.
progress: None or a callable(fraction) as in export(); returning False or raising stops the
job with frep.Cancelled and leaves no file (Ctrl-C: KeyboardInterrupt).)");
}

}  // namespace frep::python
