# SPDX-License-Identifier: MIT
"""Headless FreeCAD test of the frep workbench (run by run_freecad.py in freecadcmd): every
part feature builds a valid shape whose sizes agree with its standard and whose volume agrees
with libfrep's mesher (where the feature did not use it); every parameter reaches its part;
spreadsheet expressions, save and reopen, bad parameters, formulas, booleans, export.
Writes {"ok", "checks", "failures", "log"} to $FREP_TEST_RESULT."""

import os
import time

from harness import TMP, check, log, progress, record


# Parts whose exact BRep costs over 10 s today (herringbone gear: 16 s, its mesh 6 s; the
# screws' cut threads with their run-out: 30-50 s). The hex nut is exact (about 9 s), so the
# exact thread is checked in FreeCAD too.
SLOW_EXACT = {"herringbone_gear", "hex_bolt", "hex_screw", "socket_head_cap_screw"}


# Parameters that leave a part's model as it is at the other parameters' defaults (and the
# test's step): a bearing's d, D and B are its trade size's unless trade_size = 0, and any
# negative chamfer is the ISO 15 one; with no helix the transverse and normal modules are one;
# an internal gear's pinion_teeth only checks the pair for interference.
INERT_AT_DEFAULTS = {
    "ball_bearing": ("d", "D", "B", "chamfer"),
    "spur_gear": ("transverse",),
    "gear_pair": ("transverse",),
    "internal_gear": ("pinion_teeth",),
}


def rel_close(a, b, tol):
    return abs(a - b) <= tol * max(abs(a), abs(b), 1e-12)


def coarse_resolution(shape):
    """A CI-sized mesher cell for a model: 1/40 of its largest side."""
    lo, hi = shape.bounds()
    return max(h - l for l, h in zip(lo, hi)) / 40.0


# Sizes of the default parts from their standards (not from libfrep): the tight box of the
# shape, mm, as (x, y, z) ranges; None where the standard leaves it to the design.
# ISO 15 6204: D 47, B 14. Spur gear m 1, z 20: tip circle m (z + 2) = 22, width 6. ISO 7089
# M8 washer: d2 16, h 1.6. ISO 4032 M8 nut: s 13 across flats (on x), m 6.8. ISO 4014 M8x30
# bolt: head k 5.3 below z = 0, s 13. Spring: mean 12 + wire 1.6 = 13.6 outside, free length 30.
STANDARD_BOXES = {
    "ball_bearing": ((-23.5, 23.5), (-23.5, 23.5), (0, 14)),
    "spur_gear": ((-11, 11), (-11, 11), (0, 6)),
    "washer": ((-8, 8), (-8, 8), (0, 1.6)),
    "hex_nut": ((-6.5, 6.5), None, (0, 6.8)),
    "hex_bolt": ((-6.5, 6.5), None, (-5.3, 30)),
    "compression_spring": ((-6.8, 6.8), (-6.8, 6.8), (0, 30)),
}
# Closed-form volumes, mm^3: the M8 washer is an annulus pi/4 (16^2 - 8.4^2) 1.6.
STANDARD_VOLUMES = {"washer": 3.141592653589793 / 4 * (16 ** 2 - 8.4 ** 2) * 1.6}


def check_against_reference(obj, bodies, resolution, name):
    """The feature's shape against values the feature does not compute: the standards' sizes
    and closed-form volumes where a part has them (STANDARD_BOXES, STANDARD_VOLUMES), and for a
    shape built exactly, the volume libfrep's mesher encloses (another algorithm than the exact
    BRep lowering the feature runs, and another volume integration than OCCT's). A mesh-based shape comes from that mesher
    itself, so only its sizes and validity are checked."""
    import frep

    shape = obj.Shape
    check(shape.isValid(), "%s: Shape.isValid()" % name)
    check(not shape.isNull() and shape.Volume > 0, "%s: shape has a volume" % name)
    check(len(shape.Solids) >= len(bodies), "%s: at least one solid per body (%d for %d)"
          % (name, len(shape.Solids), len(bodies)))
    bb = shape.optimalBoundingBox() if hasattr(shape, "optimalBoundingBox") else shape.BoundBox
    got = ((bb.XMin, bb.XMax), (bb.YMin, bb.YMax), (bb.ZMin, bb.ZMax))
    box = STANDARD_BOXES.get(name)
    if box is not None:
        tol = 2.5 * resolution + 1e-3
        ok = all(want is None or (abs(g[0] - want[0]) <= tol and abs(g[1] - want[1]) <= tol)
                 for g, want in zip(got, box))
        check(ok, "%s: box %s, the standard's %s (tol %.3g)" % (
            name, [tuple(round(x, 3) for x in g) for g in got], box, tol))
    if name in STANDARD_VOLUMES:
        want = STANDARD_VOLUMES[name]
        check(rel_close(shape.Volume, want, 1e-2), "%s: volume %.2f, closed form %.2f mm^3"
              % (name, shape.Volume, want))
    ref = None
    # A mesh-based solid (ShapeMode Mesh, or Auto on a non-analytic model) is all planar
    # triangles.
    mesh_based = obj.ShapeMode == "Mesh" or (len(shape.Faces) > 200 and all(
        type(f.Surface).__name__ == "Plane" for f in shape.Faces))
    if not mesh_based:
        ref = 0.0
        for b in bodies:
            # A third of the part's cell (the chords' error goes as its square), at most 1/250
            # of its size (a chain's plates are thin against its length), finer for thin
            # bodies (a bearing's shields and cage).
            lo, hi = b.shape.bounds()
            sides = [h - l for l, h in zip(lo, hi)]
            cell = min(resolution / 3.0, 40 * resolution / 250.0, min(sides) / 8.0)
            for _ in range(4):
                try:
                    ref += frep.mass_properties(b.shape, resolution=cell).volume
                    break
                except ValueError:  # still thinner than the cells somewhere: halve them
                    cell /= 2
        # 3 %: the mesher's chords cut into curved faces by up to about a cell.
        check(rel_close(shape.Volume, ref, 3e-2),
              "%s: volume %.2f vs %.2f mm^3 enclosed by libfrep's mesh" % (name, shape.Volume, ref))
    # The output is libfrep's adaptive integration of the solids. FreeCAD's fixed Gauss rule is
    # off it by up to 0.36 % (the quadrics sample: 667.03 mm^3 where the adaptive rule gives
    # 664.62 and a mesh at 0.05 mm 664.56), and a compound's Volume is integrated apart.
    solids = sum(s.Volume for s in shape.Solids)
    check(rel_close(obj.Volume.Value, solids, 5e-3)
          and rel_close(obj.Volume.Value, shape.Volume, 5e-3),
          "%s: Volume output property %.6g vs FreeCAD's %.6g over the solids"
          % (name, obj.Volume.Value, solids))
    log("%s (%s): %d solids, %d faces, volume %.1f (mesh %s) mm^3, mass %.4g kg"
        % (name, obj.ShapeMode, len(shape.Solids), len(shape.Faces), shape.Volume,
           "%.1f" % ref if ref is not None else "-", obj.Mass.getValueAs("kg")))


def is_invalid(obj):
    """A failed rebuild: a frep feature reports it in Error (without FreeCAD's error state,
    which would print a traceback); anything else through its State."""
    return "Invalid" in obj.State or "Error" in obj.State or bool(getattr(obj, "Error", ""))


def run():
    import FreeCAD as App

    import frep
    import freecad.frep as fw
    from freecad.frep import feature

    t0 = time.time()
    doc = App.newDocument("frep_test")
    specs = frep.parts()
    check(len(specs) > 0, "frep.parts() is not empty")
    objects = {}
    resolutions = {}
    for spec in specs:
        name = spec["name"]
        obj = fw.make(doc, name)
        bodies = frep.part(name)
        whole = frep.union(*[b.shape for b in bodies])
        res = coarse_resolution(whole)
        obj.Resolution = res
        obj.FaceBudget = 20000
        # The default mode (Auto: exact where analytic); a part whose exact BRep takes longer
        # than its mesh on this CI budget is built as a mesh.
        obj.ShapeMode = "Mesh" if name in SLOW_EXACT else "Auto"
        resolutions[name] = res
        objects[name] = obj
        # One recompute per feature: a single recompute of all of them at once stalled here.
        doc.recompute()
        progress("built %s in %.1f s" % (name, time.time() - t0))
        # Every parameter is a property, CamelCase and unit-typed.
        for p in spec["params"]:
            prop = feature.property_name(spec, p["name"])
            check(prop in obj.PropertiesList, "%s: property %s" % (name, prop))
            kind = obj.getTypeIdOfProperty(prop)
            want = ("App::PropertyEnumeration" if p["choices"] else
                    "App::PropertyIntegerConstraint" if p["integer"] else
                    ("App::PropertyLength", "App::PropertyDistance") if p["unit"] == "mm" else
                    "App::PropertyAngle" if p["unit"] == "deg" else
                    "App::PropertyFloatConstraint")
            check(kind in (want if isinstance(want, tuple) else (want,)),
                  "%s: %s is %s, expected %s" % (name, prop, kind, want))
    doc.recompute()
    log("created and recomputed %d part features in %.1f s" % (len(objects), time.time() - t0))
    for name, obj in objects.items():
        check(not is_invalid(obj), "%s: recompute error: %s" % (name, obj.Error))
        if not is_invalid(obj):
            check_against_reference(obj, frep.part(name), resolutions[name], name)

    # Material: sets density and mass.
    any_obj = next(iter(objects.values()))
    any_obj.Material = "aluminium_6061"
    doc.recompute()
    alu = frep.material("aluminium_6061")
    check(rel_close(any_obj.Density.getValueAs("kg/m^3"), alu.density, 1e-9),
          "Material sets Density")
    check(rel_close(any_obj.Mass.getValueAs("kg"), any_obj.Shape.Volume * 1e-9 * alu.density, 1e-6),
          "Mass = volume x density (%s)" % any_obj.Mass.UserString)

    # Every parameter's property reaches the part: a changed value is in the values the part
    # gets and changes its model (structurally), unless the part refuses the combination or the
    # parameter does nothing at the other defaults (INERT_AT_DEFAULTS); then one change per
    # part rebuilds the FreeCAD shape to another volume.
    refused = []
    for name, obj in objects.items():
        spec = feature.part_spec(name)
        base_values = obj.Proxy.values(obj)
        base = frep.part(name, **base_values)
        rebuilt = False
        for p in spec["params"]:
            prop = feature.property_name(spec, p["name"])
            old = getattr(obj, prop)
            if p["choices"]:
                names = list(obj.getEnumerationsOfProperty(prop))
                new = names[(names.index(old) + 1) % len(names)]
                want = p["choices"][new]
            else:
                v = feature.property_value(obj, prop)
                # A step of a quarter of the room left, at most a quarter of the value (a
                # module 25 times larger would mesh a huge gear at the part's cell).
                step = 0.25 * max(abs(v), 1.0)
                new = (v + min(0.25 * (p["hi"] - v), step) if p["hi"] - v > 1e-9
                       else v - min(0.25 * (v - p["lo"]), step))
                if p["integer"]:
                    new = int(round(new)) if int(round(new)) != int(v) else int(v) + 1
                want = new
            setattr(obj, prop, new)
            values = obj.Proxy.values(obj)
            check(abs(values[p["name"]] - want) < 1e-9 and all(
                  values[k] == base_values[k] for k in values if k != p["name"]),
                  "%s.%s = %r reaches the part as %s = %r (%r)" % (
                      name, prop, new, p["name"], want, values[p["name"]]))
            try:
                changed = frep.part(name, **values)
            except ValueError as e:
                refused.append("%s.%s: %s" % (name, prop, str(e).splitlines()[0]))
                setattr(obj, prop, old)
                obj.purgeTouched()
                continue
            differs = len(changed) != len(base) or any(
                not a.shape.equals(b.shape)
                or getattr(a.material, "name", None) != getattr(b.material, "name", None)
                for a, b in zip(changed, base))
            inert = p["name"] in INERT_AT_DEFAULTS.get(name, ())
            check(differs != inert, "%s.%s %r -> %r %s the model%s" % (
                name, prop, old, new, "changes" if differs else "leaves",
                " (listed as inert at the defaults)" if inert else ""))
            if differs and not rebuilt:
                before = obj.Shape.Volume
                doc.recompute()
                rebuilt = True
                check(not is_invalid(obj) and not rel_close(obj.Shape.Volume, before, 1e-6),
                      "%s.%s %r -> %r rebuilds the shape: volume %.2f -> %.2f (%s)" % (
                          name, prop, old, new, before, obj.Shape.Volume, obj.Error))
                setattr(obj, prop, old)
                doc.recompute()
            else:
                setattr(obj, prop, old)
                obj.purgeTouched()  # the same value again: nothing to rebuild
        check(rebuilt or not spec["params"], "%s: some parameter rebuilds it" % name)
        progress("%s: %d parameters reach the part" % (name, len(spec["params"])))
    log("combinations the parts refuse (a range cannot say them): %s" % refused)

    # A formula feature, and the same change through a spreadsheet cell bound to a property.
    formula = fw.make_formula(doc, 'param r = 6 in [1, 30]  # mm: radius\nexport sphere(r) as "ball"\n')
    formula.Resolution = 0.4
    doc.recompute()
    check(not is_invalid(formula), "formula recompute: %s" % formula.Error)
    check(rel_close(formula.Shape.Volume, 4 / 3 * 3.141592653589793 * 216, 0.02),
          "formula ball volume %.1f" % formula.Shape.Volume)

    sheet = doc.addObject("Spreadsheet::Sheet", "Params")
    target = None
    for name, obj in objects.items():
        spec = feature.part_spec(name)
        for p in spec["params"]:
            if p["unit"] == "mm" and not p["integer"] and p["hi"] > p["default"]:
                target = (obj, feature.property_name(spec, p["name"]), p)
                break
        if target:
            break
    if target:
        obj, prop, p = target
        value = p["default"] + 0.1 * (p["hi"] - p["default"])
        sheet.set("A1", "%r" % value)
        doc.recompute()
        obj.setExpression(prop, "Params.A1")
        doc.recompute()
        check(abs(feature.property_value(obj, prop) - value) < 1e-6,
              "spreadsheet drives %s.%s (%g)" % (obj.Name, prop, feature.property_value(obj, prop)))
        v1 = obj.Shape.Volume
        sheet.set("A1", "%r" % p["default"])
        doc.recompute()
        check(abs(feature.property_value(obj, prop) - p["default"]) < 1e-6,
              "spreadsheet change reaches %s" % prop)
        check(not is_invalid(obj), "recompute after spreadsheet change: %s" % obj.Error)
        log("spreadsheet: %s.%s bound to Params.A1; volume %.1f -> %.1f" % (
            obj.Name, prop, v1, obj.Shape.Volume))
    else:
        # Parameterless catalogue: bind the formula's text-free Resolution instead.
        sheet.set("A1", "0.5")
        doc.recompute()
        formula.setExpression("Resolution", "Params.A1")
        doc.recompute()
        check(abs(feature.property_value(formula, "Resolution") - 0.5) < 1e-9,
              "spreadsheet drives Formula.Resolution")

    # A bad parameter keeps the last good shape and marks the feature in error.
    bad_target = None
    for name, obj in objects.items():
        spec = feature.part_spec(name)
        for p in spec["params"]:
            if p["unit"] in ("mm", "deg") and not p["integer"] and p["hi"] < 1e9:
                if obj.getTypeIdOfProperty(feature.property_name(spec, p["name"])) != "App::PropertyLength" \
                        or p["hi"] > 0:
                    bad_target = (obj, feature.property_name(spec, p["name"]), p)
                    break
        if bad_target:
            break
    if bad_target:
        obj, prop, p = bad_target
        # The spreadsheet test may have bound this property: unbind it first.
        if any(path.lstrip(".") == prop for path, _ in obj.ExpressionEngine):
            obj.setExpression(prop, None)
        good_volume = obj.Shape.Volume
        old = feature.property_value(obj, prop)
        setattr(obj, prop, p["hi"] * 3 + 10)
        doc.recompute()
        check(is_invalid(obj), "bad %s marks %s invalid" % (prop, obj.Name))
        check(prop in obj.Error and "out of range" in obj.Error,
              "error message names the property: %r" % obj.Error)
        check(obj.Shape.isValid() and rel_close(obj.Shape.Volume, good_volume, 1e-9),
              "bad parameter keeps the last good shape")
        setattr(obj, prop, old)
        doc.recompute()
        check(not is_invalid(obj) and obj.Error == "", "fixing the parameter clears the error")
        log("bad parameter: %s.%s -> %r" % (obj.Name, prop, obj.Error))
    good_volume = formula.Shape.Volume
    formula.Text = "sphere(-2)"
    doc.recompute()
    check(is_invalid(formula), "bad formula marks the feature invalid")
    check("-2" in formula.Error, "formula error message: %r" % formula.Error)
    check(rel_close(formula.Shape.Volume, good_volume, 1e-9), "bad formula keeps the shape")
    formula.Text = 'param r = 6 in [1, 30]\nexport sphere(r) as "ball"\n'
    doc.recompute()
    check(not is_invalid(formula), "formula fixed")

    # Booleans and blends of two frep features combine their models.
    a = fw.make_formula(doc, "box(20, 20, 4)", "PlateA")
    b = fw.make_formula(doc, "cylinder(4, 14)", "PegB")
    for o in (a, b):
        o.Resolution = 0.5
    union = fw.make_boolean(doc, "Union", a, b)
    blend = fw.make_boolean(doc, "RoundUnion", a, b, radius=1.5)
    diff = fw.make_boolean(doc, "Difference", a, b)
    for o in (union, blend, diff):
        o.Resolution = 0.5
    doc.recompute()
    for o in (union, blend, diff):
        check(not is_invalid(o) and o.Shape.isValid(), "%s recompute: %s" % (o.Name, o.Error))
    pi = 3.141592653589793
    check(rel_close(union.Shape.Volume, 1600 + pi * 16 * 12, 0.02),
          "union volume %.1f" % union.Shape.Volume)
    check(rel_close(diff.Shape.Volume, 1600 - pi * 16 * 2, 0.02), "difference volume %.1f"
          % diff.Shape.Volume)
    check(blend.Shape.Volume > union.Shape.Volume, "a round union adds a fillet")
    b.Placement = App.Placement(App.Vector(5, 0, 0), App.Rotation())
    doc.recompute()
    check(abs(union.Shape.BoundBox.XMax - 10.0) < 0.3 and abs(union.Shape.BoundBox.ZMax - 14) < 0.3,
          "boolean follows the tool's placement")

    # Export through the module's writers.
    formats = frep.export_formats()
    for ext in (".step", ".stl", ".3mf", ".scad"):
        if ext not in formats:
            log("export %s: not in this module" % ext)
            continue
        path = os.path.join(TMP, "export" + ext)
        fw.export([union, formula], path, resolution=1.0)
        check(os.path.exists(path) and os.path.getsize(path) > 100, "export %s" % ext)
    if ".step" in formats:
        import Part

        s = Part.read(os.path.join(TMP, "export.step"))
        check(s.isValid() and len(s.Solids) == 2, "STEP reads back as 2 solids (%d)" % len(s.Solids))

    # Save, close, reopen, recompute: proxies come back with their type and shapes.
    saved = {o.Name: (type(o.Proxy).__name__, o.Shape.Volume, len(o.Shape.Solids))
             for o in doc.Objects if feature.is_frep_feature(o) and not is_invalid(o)}
    path = os.path.join(TMP, "frep_test.FCStd")
    doc.saveAs(path)
    App.closeDocument(doc.Name)
    doc = App.openDocument(path)
    for name, (kind, volume, solids) in saved.items():
        obj = doc.getObject(name)
        check(obj is not None and type(obj.Proxy).__name__ == kind
              and type(obj.Proxy).__module__ == "freecad.frep.feature",
              "%s reopens with a %s proxy (%s)" % (name, kind, type(getattr(obj, "Proxy", None))))
        obj.touch()
    doc.recompute()
    for name, (kind, volume, solids) in saved.items():
        obj = doc.getObject(name)
        check(not is_invalid(obj) and obj.Shape.isValid(), "%s recomputes after reopen" % name)
        check(rel_close(obj.Shape.Volume, volume, 1e-6) and len(obj.Shape.Solids) == solids,
              "%s: same shape after reopen (%.2f vs %.2f)" % (name, obj.Shape.Volume, volume))
    log("total %.1f s" % (time.time() - t0))


record(run, "features")
