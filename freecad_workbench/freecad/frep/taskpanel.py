# SPDX-License-Identifier: MIT
"""The task panel of a formula shape: its .frep text, checked as it is typed, with the parse
error (file:line:col, the source line and a caret) shown inline under the editor."""

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from freecad.frep import feature

# The panel on screen, for macros and tests that drive it.
current = None


class FormulaPanel:
    """Edits obj.Text; OK applies and recomputes, Cancel leaves the feature as it was."""

    def __init__(self, obj):
        global current
        self.obj = obj
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("frep formula: %s" % obj.Label)
        layout = QtGui.QVBoxLayout(self.form)
        self.editor = QtGui.QPlainTextEdit(self.form)
        mono = QtGui.QFont("Monospace")
        mono.setStyleHint(QtGui.QFont.TypeWriter)
        self.editor.setFont(mono)
        self.editor.setPlainText(obj.Text)
        self.editor.setMinimumHeight(200)
        self.status = QtGui.QLabel(self.form)
        self.status.setFont(mono)
        self.status.setWordWrap(False)
        self.status.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        layout.addWidget(QtGui.QLabel(".frep text (a shape expression or whole statements):"))
        layout.addWidget(self.editor)
        layout.addWidget(self.status)
        self.timer = QtCore.QTimer(self.form)
        self.timer.setSingleShot(True)
        self.timer.setInterval(300)
        self.timer.timeout.connect(self.check)
        self.editor.textChanged.connect(self.timer.start)
        self.check()
        current = self

    def text(self):
        return self.editor.toPlainText()

    def set_text(self, text):
        """Replaces the text and checks it at once (as typing does after a pause)."""
        self.editor.setPlainText(text)
        return self.check()

    def check(self):
        """Parses the text; returns the error message, or '' when it parses."""
        try:
            parsed = feature.parse_formula(self.text())
        except Exception as e:  # the parser's message is the one to show
            self.status.setStyleSheet("color: #b00020;")
            self.status.setText(str(e))
            return str(e)
        self.status.setStyleSheet("color: #1b5e20;")
        self.status.setText("OK: %d bod%s" % (len(parsed.bodies),
                                               "y" if len(parsed.bodies) == 1 else "ies"))
        return ""

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        global current
        if self.check():
            return False  # keep the panel open on an error
        self.obj.Text = self.text()
        self.obj.Document.recompute()
        Gui.Control.closeDialog()
        Gui.ActiveDocument.resetEdit()
        current = None
        return True

    def reject(self):
        global current
        Gui.Control.closeDialog()
        Gui.ActiveDocument.resetEdit()
        current = None
        App.Console.PrintMessage("frep: formula edit cancelled\n")
        return True
