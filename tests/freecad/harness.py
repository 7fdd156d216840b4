# SPDX-License-Identifier: MIT
"""The shared head of the FreeCAD test scripts (features_test.py, gui_test.py): the result
record run_freecad.py reads back from $FREP_TEST_RESULT, and how a script adds to it.
run_freecad.py puts this folder on PYTHONPATH, since freecadcmd does not."""

import os
import time

RESULT = os.environ.get("FREP_TEST_RESULT", "/tmp/frep_freecad_result.json")
TMP = os.environ.get("FREP_TEST_TMP", "/tmp")
state = {"ok": False, "checks": 0, "failures": [], "log": []}


def check(cond, what):
    state["checks"] += 1
    if not cond:
        state["failures"].append(what)
    return cond


def log(line):
    state["log"].append(line)
    progress(line)


def progress(line):
    """Appends a line to $FREP_TEST_RESULT.progress at once, so a hang shows where it was."""
    with open(RESULT + ".progress", "a") as f:
        f.write("%.1f %s\n" % (time.time(), line))
