# SPDX-License-Identifier: MIT
# Run by freecadcmd: imports a .scad file with FreeCAD's OpenSCAD importer (importCSG, which
# calls openscad to make a .csg first) and writes what it found as JSON. freecadcmd exits 0 even
# on an uncaught exception, so every outcome is written to the result file and the exit code
# is set with os._exit.
import json
import os
import traceback

result_path = os.environ["FREP_RESULT"]


def finish(data, code):
    with open(result_path, "w") as f:
        json.dump(data, f)
    os._exit(code)


try:
    import FreeCAD

    prefs = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/OpenSCAD")
    prefs.SetString("openscadexecutable", os.environ["FREP_OPENSCAD"])
    import importCSG

    doc = importCSG.open(os.environ["FREP_SCAD"])
    doc.recompute()
    solids = []
    kinds = []
    for obj in doc.RootObjects:
        shape = getattr(obj, "Shape", None)
        if shape is None or not shape.Solids:
            continue  # e.g. the 2D profile of a rotate_extrude
        kinds.append(obj.TypeId)
        solids.extend(shape.Solids)
    if not solids:
        finish({"ok": False, "error": "no solid imported"}, 1)
    # BoundBox may be loose around curved faces; the optimal box is measured on the surface.
    boxes = [s.optimalBoundingBox() for s in solids]
    box = boxes[0]
    for b in boxes[1:]:
        box.add(b)
    finish(
        {
            "ok": True,
            "solids": len(solids),
            "valid": all(s.isValid() for s in solids),
            "volume": sum(s.Volume for s in solids),
            "box": [box.XMin, box.YMin, box.ZMin, box.XMax, box.YMax, box.ZMax],
            "root_kinds": kinds,
        },
        0,
    )
except Exception:
    finish({"ok": False, "error": traceback.format_exc()}, 1)
