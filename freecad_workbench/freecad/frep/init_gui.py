# SPDX-License-Identifier: MIT
"""The frep workbench (GUI): toolbars and a menu of part, formula, boolean and export commands.
Commands are imported lazily, in Initialize(), so FreeCAD starts fast."""

import FreeCADGui as Gui

from freecad.frep import icon


class FrepWorkbench(Gui.Workbench):
    """Parametric F-rep parts: bearings, gears, springs, chains, fasteners and formula shapes."""

    MenuText = "frep"
    ToolTip = "Parametric F-rep parts (frep): gears, bearings, springs, chains, formula shapes"
    Icon = icon("frep")

    def GetClassName(self):
        return "Gui::PythonWorkbench"

    def Initialize(self):
        from freecad.frep import commands

        groups = commands.register()
        self.appendToolbar("frep parts", groups["parts"])
        self.appendToolbar("frep tools", groups["tools"] + groups["booleans"])
        self.appendMenu("frep", groups["parts"] + ["Separator"] + groups["tools"])
        if groups["samples"]:
            self.appendMenu(["frep", "Paper samples"], groups["samples"])
        self.appendMenu(["frep", "Booleans and blends"], groups["booleans"])

    def Activated(self):
        pass

    def Deactivated(self):
        pass


Gui.addWorkbench(FrepWorkbench())
