# SPDX-License-Identifier: MIT
"""Headless FreeCAD test (run by run_freecad.py in freecadcmd, which also fails it when the
output holds a Python traceback) of how features report: Mass, Volume, Density and Area are
read-only quantities with units, also after save and reopen and in a schema 1 document whose
outputs were floats; a failed rebuild is one line naming the property and its range, keeps the
last good shape and is not rebuilt until an input changes; messages name properties
(FaceBudget, ShapeMode), not command-line flags; Tolerance meshes within it.
Writes {"ok", "checks", "failures", "log"} to $FREP_TEST_RESULT."""

import json
import math
import os
import shutil

from harness import TMP, check, log, record

DATA = os.path.join(os.environ["FREP_SOURCE_DIR"], "tests", "data", "freecad")


def rel_close(a, b, tol):
    return abs(a - b) <= tol * max(abs(a), abs(b), 1e-12)


def check_outputs(App, obj, what):
    """The four outputs: types, units, read-only."""
    kinds = {"Volume": "App::PropertyVolume", "Area": "App::PropertyArea",
             "Mass": "App::PropertyQuantity", "Density": "App::PropertyQuantity"}
    units = {"Volume": "mm^3", "Area": "mm^2", "Mass": "kg", "Density": "kg/m^3"}
    for name, kind in kinds.items():
        check(obj.getTypeIdOfProperty(name) == kind, "%s: %s is a %s (%s)"
              % (what, name, kind, obj.getTypeIdOfProperty(name)))
        check(getattr(obj, name).Unit == App.Units.Unit(units[name]),
              "%s: %s has unit %s (%s)" % (what, name, units[name], getattr(obj, name).Unit))
        check("ReadOnly" in obj.getEditorMode(name), "%s: %s is read-only" % (what, name))


def run():
    import FreeCAD as App

    import frep
    import freecad.frep as fw
    from freecad.frep import feature

    steel = frep.material("steel")
    doc = App.newDocument("outputs")

    # 1. Quantities on a new feature: a steel ball of radius 6 (exact sphere).
    ball = fw.make_formula(doc, 'material steel\nexport sphere(6) as "ball"\n', "Ball")
    ball.Resolution = 0.5
    doc.recompute()
    check(not ball.Error, "ball builds: %s" % ball.Error)
    check_outputs(App, ball, "new ball")
    v = 4 / 3 * math.pi * 216
    check(rel_close(ball.Volume.Value, v, 1e-3), "Volume %s" % ball.Volume.UserString)
    check(rel_close(ball.Area.Value, 4 * math.pi * 36, 1e-3), "Area %s" % ball.Area.UserString)
    check(rel_close(ball.Density.getValueAs("kg/m^3"), steel.density, 1e-9),
          "Density %s" % ball.Density.UserString)
    check(rel_close(ball.Mass.getValueAs("g"), v * 1e-9 * steel.density * 1000, 1e-3),
          "Mass %s" % ball.Mass.UserString)
    check(ball.Mass.UserString.endswith(" g") or ball.Mass.UserString.endswith(" kg"),
          "Mass shows in the unit schema: %r" % ball.Mass.UserString)
    log("ball: Volume %s, Area %s, Mass %s, Density %s" % (
        ball.Volume.UserString, ball.Area.UserString, ball.Mass.UserString,
        ball.Density.UserString))
    mass = ball.Mass.getValueAs("kg")

    # A feature with a parameter bound to a spreadsheet keeps the binding through reopen.
    sheet = doc.addObject("Spreadsheet::Sheet", "Params")
    sheet.set("A1", "6")
    bound = fw.make(doc, "hex_nut")
    bound.Resolution = 0.5
    doc.recompute()
    bound.setExpression("Size", "Params.A1")
    doc.recompute()
    check(bound.Size == 6 and not bound.Error, "Size bound to Params.A1 (%s: %s)" % (bound.Size, bound.Error))

    # 2. Units survive save and reopen; reopening leaves the feature up to date.
    path = os.path.join(TMP, "outputs.FCStd")
    doc.saveAs(path)
    App.closeDocument(doc.Name)
    doc = App.openDocument(path)
    ball = doc.getObject("Ball")
    check_outputs(App, ball, "reopened ball")
    check(rel_close(ball.Mass.getValueAs("kg"), mass, 1e-12), "reopened Mass %s" % ball.Mass.UserString)
    check("Touched" not in ball.State and not ball.ExpressionEngine,
          "reopening leaves no expression and no touch: %s %s" % (ball.State, ball.ExpressionEngine))
    bound = doc.getObject("HexNut")
    check_outputs(App, bound, "reopened nut")
    check([(p.lstrip("."), e) for p, e in bound.ExpressionEngine] == [("Size", "Params.A1")]
          and bound.Size == 6, "the nut keeps its expression: %s" % bound.ExpressionEngine)
    doc.getObject("Params").set("A1", "8")
    doc.recompute()
    check(bound.Size == 8 and not bound.Error, "the spreadsheet still drives Size (%s)" % bound.Size)

    # 3. A schema 1 document: its float outputs become quantities of the same value.
    with open(os.path.join(DATA, "legacy_v1.json")) as f:
        legacy = json.load(f)
    del feature.MIGRATION_LOG[:]
    copy = os.path.join(TMP, "legacy_copy.FCStd")
    shutil.copy(os.path.join(DATA, "legacy_v1.FCStd"), copy)
    ldoc = App.openDocument(copy)
    for rec in legacy["objects"]:
        obj = ldoc.getObject(rec["name"])
        check_outputs(App, obj, "legacy " + rec["name"])
        props = rec["properties"]
        check(rel_close(obj.Mass.getValueAs("kg"), props["Mass"]["value"], 1e-12)
              and rel_close(obj.Volume.Value, props["Volume"]["value"], 1e-12)
              and rel_close(obj.Density.getValueAs("kg/m^3"), props["Density"]["value"], 1e-12),
              "legacy %s keeps Mass %s, Volume %s, Density %s" % (
                  rec["name"], obj.Mass.UserString, obj.Volume.UserString, obj.Density.UserString))
        lines = [x for x in feature.MIGRATION_LOG if (": %s:" % obj.Label) in x and "quantity" in x]
        check(len(lines) == 3, "legacy %s: a line per migrated output: %s" % (rec["name"], lines))
    gear = ldoc.getObject("SpurGear")
    log("legacy gear: Mass %s (was %g kg), Density %s" % (
        gear.Mass.UserString, next(r for r in legacy["objects"] if r["name"] == "SpurGear")
        ["properties"]["Mass"]["value"], gear.Density.UserString))
    App.closeDocument(ldoc.Name)

    # 4. A bad parameter: one line naming the property and its range, the last good shape
    # kept, no rebuild until an input changes.
    rivet = fw.make(doc, "rivet")
    rivet.Resolution = 0.4
    doc.recompute()
    good = rivet.Shape.Volume
    check(not rivet.Error and good > 0, "rivet builds: %s" % rivet.Error)
    rivet.D = 60  # the rivet's d (shank diameter) is the property D; valid [0.5, 50]
    doc.recompute()
    check(rivet.Error == "D = 60 is out of range; valid: [0.5, 50]",
          "one line naming the property and its range: %r" % rivet.Error)
    check(rel_close(rivet.Shape.Volume, good, 1e-12) and rivet.Shape.isValid(),
          "the last good shape is kept")
    check(rivet.Volume.Value > 0 and rel_close(rivet.Volume.Value, good, 1e-6),
          "the outputs stay those of the last good shape")
    builds = rivet.Proxy.rebuilds
    doc.recompute()
    ball.touch()
    doc.recompute()
    check(rivet.Proxy.rebuilds == builds, "a failed feature is not rebuilt by later recomputes "
          "(%d -> %d)" % (builds, rivet.Proxy.rebuilds))
    rivet.Length = 15
    doc.recompute()
    check(rivet.Proxy.rebuilds == builds + 1 and rivet.Error.startswith("D = 60"),
          "changing an input rebuilds it (%d) and reports again" % rivet.Proxy.rebuilds)
    rivet.D = 4
    doc.recompute()
    check(not rivet.Error and not rel_close(rivet.Shape.Volume, good, 1e-6),
          "fixing it rebuilds (volume %.1f)" % rivet.Shape.Volume)
    log("bad parameter: %r" % "D = 60 is out of range; valid: [0.5, 50]")

    # A failing formula: the parse error (several lines) is kept whole in Error.
    bad = fw.make_formula(doc, "sphere(5) +* box(1, 2, 3)", "Bad")
    doc.recompute()
    check(bad.Error and "Traceback" not in bad.Error and "<formula>:1:" in bad.Error,
          "a parse error in Error: %r" % bad.Error)

    # 5. Messages name properties, not flags: a mesh over the face budget, an exact mode refused.
    blob = fw.make_formula(doc, "round_union(sphere(5), cylinder(2, 12), 1)", "Blob")
    blob.Resolution = 0.3
    blob.FaceBudget = 100
    blob.ShapeMode = "Mesh"
    doc.recompute()
    check("FaceBudget" in blob.Error and "--" not in blob.Error,
          "the face budget message names FaceBudget: %r" % blob.Error)
    log("face budget: %s" % blob.Error)
    # A budget the default decimation misses (2466 faces here) is met by a coarser mesh, not
    # refused (the corkscrew sample failed at its defaults so): one valid solid within it.
    blob.FaceBudget = 1000
    doc.recompute()
    check(not blob.Error and blob.Shape.isValid() and len(blob.Shape.Solids) == 1
          and len(blob.Shape.Faces) <= 1000,
          "a budget under the default mesh is met: %d faces, %r" % (len(blob.Shape.Faces), blob.Error))
    blob.FaceBudget = 20000
    blob.ShapeMode = "Exact"
    doc.recompute()
    check("ShapeMode" in blob.Error and "--" not in blob.Error,
          "the exact-mode message names ShapeMode: %r" % blob.Error)
    log("exact mode: %s" % blob.Error)
    # 6. Tolerance: a mesh-based ball within 0.05 mm of the sphere r = 5 (vertices and face
    # centres), its volume within area x tolerance; a coarser tolerance takes fewer faces; one
    # above the model's size is refused by the property's name, keeping the last shape.
    mball = fw.make_formula(doc, "sphere(5)", "MeshBall")
    mball.ShapeMode = "Mesh"
    faces = {}
    for tol in (0.05, 0.5):
        mball.Tolerance = tol
        doc.recompute()
        s = mball.Shape
        check(not mball.Error and s.isValid() and len(s.Solids) == 1,
              "Tolerance %g: one valid solid (%r)" % (tol, mball.Error))
        far = max([abs(v.Point.Length - 5) for v in s.Vertexes] +
                  [abs(f.CenterOfMass.Length - 5) for f in s.Faces])
        check(far <= tol + 1e-6, "Tolerance %g: vertices and face centres within it (%g)" % (tol, far))
        check(abs(s.Volume - 4 / 3 * math.pi * 125) <= 4 * math.pi * 25 * tol,
              "Tolerance %g: volume %g" % (tol, s.Volume))
        faces[tol] = len(s.Faces)
    check(faces[0.5] < faces[0.05], "a coarser tolerance, fewer faces: %r" % faces)
    mball.Tolerance = 1000
    doc.recompute()
    check(mball.Error.startswith("Tolerance = 1000") and mball.Shape.isValid()
          and len(mball.Shape.Faces) == faces[0.5],
          "a tolerance above the size names Tolerance and keeps the shape: %r" % mball.Error)
    log("tolerance: %r faces; %s" % (faces, mball.Error))
    check(feature.freecad_message("step: face_budget = 0 is out of range; valid: >= 1")
          == "FaceBudget = 0 is out of range; valid: >= 1", "option names become properties")


record(run, "outputs and errors")
