# SPDX-License-Identifier: MIT
"""Measures the recompute time of every part and sample at its defaults in freecadcmd, as a
new user gets them (default Resolution, FaceBudget and ShapeMode): one line per part in the
result log, those over 2 s marked. Not a ctest (minutes of work); run it with
  python3 tests/freecad/run_freecad.py --mode cmd --timeout 1800 --build-dir build \\
      --source-dir . --script tests/freecad/recompute_times.py
FREP_PARTS (comma-separated names) measures only those."""

import os
import time

from harness import check, log, progress, record


def run():
    import FreeCAD as App

    import frep
    import freecad.frep as fw

    doc = App.newDocument("times")
    slow = []
    only = [n for n in os.environ.get("FREP_PARTS", "").split(",") if n]
    for spec in frep.parts():
        if only and spec["name"] not in only:
            continue
        obj = fw.make(doc, spec["name"])
        t0 = time.time()
        doc.recompute()
        dt = time.time() - t0
        ok = not obj.Error and obj.Shape.isValid()
        progress("%s %.2f s" % (spec["name"], dt))
        log("%-22s %6.2f s  %s%s" % (spec["name"], dt, "valid" if ok else "ERROR " + obj.Error,
                                     "  (> 2 s)" if dt > 2 else ""))
        check(ok, "%s builds at its defaults: %s" % (spec["name"], obj.Error))
        if dt > 2:
            slow.append(spec["name"])
        doc.removeObject(obj.Name)
    log("over 2 s: %s" % (", ".join(slow) or "none"))


record(run, "recompute times")
