# SPDX-License-Identifier: MIT
# Run by freecadcmd from freecad_step_test.cpp: reads the STEP file FREP_STEP_FILE with
# Part.read, inserts the one-body file FREP_STEP_SINGLE with Import.insert, and writes what it
# found as JSON to FREP_STEP_RESULT. freecadcmd exits 0 even after an uncaught exception, so the
# result file is the verdict. (FreeCAD 0.20's Import.insert crashes headless on any STEP
# assembly, its own exports included, so the assembly's names are checked with OCCT's reader.)
import json
import os
import traceback

result = {"ok": False}
try:
    import FreeCAD
    import Import
    import Part

    path = os.environ["FREP_STEP_FILE"]
    shape = Part.read(path)
    result["valid"] = bool(shape.isValid())
    result["volume"] = shape.Volume
    result["solids"] = len(shape.Solids)
    b = shape.BoundBox
    result["bbox"] = [b.XMin, b.YMin, b.ZMin, b.XMax, b.YMax, b.ZMax]
    result["surfaces"] = sorted({type(f.Surface).__name__ for f in shape.Faces})
    doc = FreeCAD.newDocument("step")
    Import.insert(os.environ["FREP_STEP_SINGLE"], doc.Name)
    result["labels"] = sorted(o.Label for o in doc.Objects if hasattr(o, "Shape")
                              and o.Shape.Solids and o.TypeId == "Part::Feature")
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(os.environ["FREP_STEP_RESULT"], "w") as f:
    json.dump(result, f)
os._exit(0)
