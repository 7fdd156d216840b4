# SPDX-License-Identifier: MIT
"""The parametric frep features: a catalogue part, a .frep formula shape, and a boolean or
blend of two frep features. One rebuild path (``FeatureBase.execute``): the feature's frep
bodies (``model_bodies``) become an exact BRep solid where the model is analytic and a
decimated mesh solid elsewhere. Proxy state is JSON-safe so documents save and reopen on
FreeCAD 0.20 (``__getstate__``) and 1.0 (``dumps``)."""

import FreeCAD as App
import Part

import frep  # the compiled module (libfrep), installed next to this package

from . import icon, migration

# The schema version of the properties a feature stores (FrepSchema); see migration.py.
SCHEMA = migration.SCHEMA
VERSION = SCHEMA  # the proxy's own record of it (schema 1 files say 1)

# Property names FreeCAD or this module already use; a part parameter of such a name gets a
# "Param" suffix.
_RESERVED = migration.V1_RESERVED | {"FrepSchema", "FrepParameters", "Area"}

# The derived outputs of every feature: name -> (property type, internal unit for a
# PropertyQuantity or None, documentation). FreeCAD 0.20 has no mass or density property, so
# those are PropertyQuantity, whose unit _give_units() sets.
OUTPUTS = {
    "Density": ("App::PropertyQuantity", "kg/mm^3", "Density of the material (output)"),
    "Mass": ("App::PropertyQuantity", "kg", "Mass of the bodies (output)"),
    "Volume": ("App::PropertyVolume", None, "Volume of the bodies (output)"),
    "Area": ("App::PropertyArea", None, "Surface area of the bodies (output)"),
}


def _give_units(obj):
    """Gives Mass and Density their units where they have none (new, or read from a file:
    FreeCAD 0.20 saves a dynamic PropertyQuantity without its unit and lets Python set one
    only through an expression). Each gets the expression "value unit", which a recompute of
    this object alone (with the rebuild skipped) applies, and then loses it again."""
    missing = [n for n, (_, unit, _) in OUTPUTS.items()
               if unit and n in obj.PropertiesList and getattr(obj, n).Unit == App.Units.Unit()]
    if not missing:
        return
    touched = "Touched" in obj.State
    # The user's expressions are set aside, so the recompute evaluates only these (on restore
    # the objects they read may not be computed yet).
    others = [(path, expr) for path, expr in obj.ExpressionEngine
              if path.lstrip(".") not in missing]
    for path, _ in others:
        obj.setExpression(path, None)
    for name in missing:
        value = float(getattr(obj, name).Value)
        obj.setExpression(name, "%r %s" % (value, OUTPUTS[name][1]))
    obj.Proxy.units_only = True
    try:
        obj.recompute()
    finally:
        obj.Proxy.units_only = False
        for name in missing:
            obj.setExpression(name, None)
        for path, expr in others:
            obj.setExpression(path, expr)
    if touched:
        obj.touch()
    else:
        obj.purgeTouched()

MATERIAL_DEFAULT = "Part default"

# Boolean and blend operations of BooleanFeature: name -> (frep function, takes a radius).
OPERATIONS = {
    "Union": (lambda a, b, r: a | b, False),
    "Intersection": (lambda a, b, r: a & b, False),
    "Difference": (lambda a, b, r: a - b, False),
    "RoundUnion": (lambda a, b, r: frep.round_union(a, b, r), True),
    "RoundIntersection": (lambda a, b, r: frep.round_intersection(a, b, r), True),
    "RoundDifference": (lambda a, b, r: frep.round_difference(a, b, r), True),
    "SuperEllipticUnion": (lambda a, b, r: frep.super_elliptic_union(a, b, r, r, 2.0), True),
    "DisplacementUnion": (lambda a, b, r: frep.displacement_union(a, b, r, 2 * r, 2 * r), True),
}

_GROUP_FREP = "frep"
_BIG = 1e12  # stands for an unbounded side of a parameter range
_INT_MAX = 2**31 - 1


def camel(name):
    """The FreeCAD property name of a snake_case parameter: pressure_angle -> PressureAngle."""
    return migration.camel(name, _RESERVED)


def param_properties(spec):
    """(parameter dict, property name) for every parameter of a part spec, named as a new
    feature names them. Names that would collide in CamelCase (a bearing's d and D) keep their
    own spelling. A saved feature keeps the names it was made with: see parameter_map()."""
    names = [p["name"] for p in spec["params"]]
    return list(zip(spec["params"], migration.v1_property_names(names, _RESERVED)))


def property_name(spec, param_name):
    """The property a new feature of the part ``spec`` gives the parameter ``param_name``."""
    for p, prop in param_properties(spec):
        if p["name"] == param_name:
            return prop
    raise ValueError("part %s has no parameter '%s'" % (spec["name"], param_name))


def parameter_map(obj):
    """The map parameter name -> property name a feature stores (FrepParameters)."""
    return dict(obj.FrepParameters) if "FrepParameters" in obj.PropertiesList else {}


def parameter_property(obj, param_name):
    """The property holding the parameter ``param_name`` of the part feature ``obj``."""
    prop = parameter_map(obj).get(param_name)
    if prop is None:
        raise ValueError("%s has no parameter '%s'" % (obj.Label, param_name))
    return prop


# What the last restores migrated, one line each (also printed to the report view).
MIGRATION_LOG = []


def _log_migration(obj, text):
    line = "frep: %s: %s" % (obj.Label, text)
    MIGRATION_LOG.append(line)
    App.Console.PrintMessage(line + "\n")


# Command-line wording in libfrep's messages and what a FreeCAD user sets instead.
_CLI_WORDING = [
    (r"raise it with --face-budget (\d+)", r"raise FaceBudget to \1"),
    (r"--face-budget", "FaceBudget"),
    (r"use --step-mode auto or mesh", "set ShapeMode to Auto or Mesh"),
    (r"try --step-mode mesh", "try ShapeMode Mesh"),
    (r"--step-mode (\w+)", lambda m: "ShapeMode " + m.group(1).capitalize()),
    (r"--resolution", "Resolution"),
    (r"--tolerance", "Tolerance"),
    (r"allow a coarser mesh", "allow a coarser mesh (a larger Resolution)"),
]
# libfrep's names of the options that are common properties of every feature.
_OPTION_PROPERTIES = {"face_budget": "FaceBudget", "resolution": "Resolution",
                      "tolerance": "Tolerance"}


def freecad_message(text, names=None):
    """A libfrep message as FreeCAD shows it: property names instead of parameter names and
    command-line flags (``names``: parameter -> property; the common options are added), and
    without the "part NAME: ", "step: " or mesher function head the feature's label replaces."""
    import re

    names = dict(_OPTION_PROPERTIES, **(names or {}))
    text = re.sub(r"^(part \w+|step|mesh_to_tolerance|mesh_shape): ", "", text)
    for pattern, repl in _CLI_WORDING:
        text = re.sub(pattern, repl, text)

    # A parameter name is replaced where it is a term (next to =, <, +, ...), not in prose.
    def term(m):
        word = m.group(0)
        before = text[:m.start()].rstrip()[-1:]
        after = text[m.end():].lstrip()[:1]
        if word in names and (after in ("=", "<", ">", "!", "+", "-", "*", "/")
                              or before in ("=", "<", ">", "+", "-", "*", "/")):
            return names[word]
        return word

    return re.sub(r"(?<![\w.-])[A-Za-z_]\w*(?![\w.])", term, text)


_spec_cache = {}


def part_spec(name):
    """The frep.parts() entry of the part ``name``; ValueError naming the valid ones."""
    if not _spec_cache:
        for p in frep.parts():
            _spec_cache[p["name"]] = p
    if name not in _spec_cache:
        raise ValueError("unknown part '%s'; valid: %s" % (name, ", ".join(sorted(_spec_cache))))
    return _spec_cache[name]


def part_title(name):
    """A menu title for a part name: ball_bearing -> Ball bearing."""
    return name.replace("_", " ").capitalize()


def _finite(x, default):
    return x if abs(x) < _BIG else default


def _param_doc(p):
    if p.get("choices"):
        return "%s (%s: %s)" % (p["doc"], p["name"], ", ".join(migration.choice_names(p["choices"])))
    unit = (" " + p["unit"]) if p["unit"] else ""
    lo = "-inf" if p["lo"] <= -_BIG else "%g" % p["lo"]
    hi = "inf" if p["hi"] >= _BIG else "%g" % p["hi"]
    return "%s (%s: [%s, %s]%s)" % (p["doc"], p["name"], lo, hi, unit)


def add_param_property(obj, p, prop, group):
    """Adds the unit-typed property ``prop`` of the part parameter ``p`` (a frep.parts() dict)."""
    if prop in obj.PropertiesList:
        return prop
    doc = _param_doc(p)
    if p.get("choices"):
        # An option: its choices by name, as the part and the CLI accept them.
        obj.addProperty("App::PropertyEnumeration", prop, group, doc)
        setattr(obj, prop, migration.choice_names(p["choices"]))
        setattr(obj, prop, migration.choice_name(p["choices"], p["default"]))
    elif p["integer"]:
        obj.addProperty("App::PropertyIntegerConstraint", prop, group, doc)
        lo = int(max(_finite(p["lo"], -_INT_MAX), -_INT_MAX))
        hi = int(min(_finite(p["hi"], _INT_MAX), _INT_MAX))
        setattr(obj, prop, (int(p["default"]), lo, hi, 1))
    elif p["unit"] == "mm":
        # Length refuses negative values; a parameter that may be negative is a Distance.
        kind = "App::PropertyLength" if p["lo"] >= 0 else "App::PropertyDistance"
        obj.addProperty(kind, prop, group, doc)
        setattr(obj, prop, p["default"])
    elif p["unit"] == "deg":
        obj.addProperty("App::PropertyAngle", prop, group, doc)
        setattr(obj, prop, p["default"])
    else:
        obj.addProperty("App::PropertyFloatConstraint", prop, group, doc)
        lo = _finite(p["lo"], -_BIG)
        hi = _finite(p["hi"], _BIG)
        step = (hi - lo) / 100.0 if hi - lo < _BIG else 0.1
        setattr(obj, prop, (float(p["default"]), float(lo), float(hi), step if step > 0 else 0.1))
    return prop


def property_value(obj, prop):
    """A property's value as a plain number (mm, degrees, counts)."""
    v = getattr(obj, prop)
    return float(v.Value) if hasattr(v, "Value") else float(v)


def is_option(obj, prop):
    """True when ``prop`` is an option parameter's enumeration (schema 4)."""
    return obj.getTypeIdOfProperty(prop) == "App::PropertyEnumeration"


def parameter_value(obj, prop, p):
    """The value the part gets for its parameter ``p`` (a frep.parts() dict) from the property
    ``prop``: the number of the chosen choice for an option, else the plain number."""
    if p.get("choices") and is_option(obj, prop):
        return p["choices"][getattr(obj, prop)]
    v = property_value(obj, prop)
    return int(round(v)) if p["integer"] else v


def set_parameter(obj, prop, p, value):
    """Sets the property ``prop`` of the parameter ``p`` to ``value`` (an option takes a
    choice's name or its number); ValueError naming the valid choices for an unknown one."""
    if p.get("choices") and is_option(obj, prop):
        name = migration.choice_name(p["choices"], value)
        if name is None:
            raise ValueError("%s = %r is not a choice; valid: %s" % (
                prop, value, ", ".join("%s (%d)" % (n, p["choices"][n])
                                       for n in migration.choice_names(p["choices"]))))
        value = name
    elif p["integer"]:
        value = int(round(value))
    setattr(obj, prop, value)


def placement_rows(placement):
    """The 4x4 matrix rows of a FreeCAD placement (mm)."""
    m = placement.toMatrix()
    return [
        [m.A11, m.A12, m.A13, m.A14],
        [m.A21, m.A22, m.A23, m.A24],
        [m.A31, m.A32, m.A33, m.A34],
        [0.0, 0.0, 0.0, 1.0],
    ]


def placed_bodies(obj):
    """The frep bodies of a frep feature, moved by the feature's Placement."""
    bodies = obj.Proxy.model_bodies(obj)
    if obj.Placement.isIdentity():
        return bodies
    rows = placement_rows(obj.Placement)
    return [frep.Body(b.name, frep.affine(b.shape, rows), b.material) for b in bodies]


def is_frep_feature(obj):
    """True for a feature made by this workbench."""
    return obj is not None and isinstance(getattr(obj, "Proxy", None), FeatureBase)


def _solids_from_mesh(vertices, triangles):
    """A solid of planar faces from a closed (vertices, triangles) mesh."""
    import Mesh

    # The list-of-triangles form: FreeCAD 0.20 crashes on Mesh.Mesh((points, facets)).
    pts = [tuple(float(c) for c in p) for p in vertices]
    mesh = Mesh.Mesh([[pts[a], pts[b], pts[c]] for a, b, c in triangles.tolist()])
    sewn = Part.Shape()
    sewn.makeShapeFromMesh(mesh.Topology, 0.01, True)
    solids = [Part.Solid(shell) for shell in sewn.Shells]
    for solid in solids:
        if solid.Volume < 0:
            solid.reverse()
    return solids


SHAPE_MODES = ["Auto", "Exact", "Mesh"]

# Rebuilds that ask to stop at the next progress report (request_cancel()); Esc does the same
# through FreeCAD's progress bar.
_cancel = {"requested": False}


def request_cancel():
    """Stops the running rebuild (or else the next one) at its next progress report, as Esc
    does in the GUI."""
    _cancel["requested"] = True


def takes_progress(function):
    """True when a frep function accepts ``progress=callable(fraction)`` (modules that have the
    progress interface say so in the docstring); older modules run without a progress bar."""
    return "progress" in (getattr(function, "__doc__", "") or "")


def cancelled_error():
    """The exception type frep raises for a stopped job (frep.Cancelled), or a stand-in."""
    return getattr(frep, "Cancelled", None) or Cancelled


class Cancelled(RuntimeError):
    """A rebuild stopped by Esc or request_cancel(), for modules without frep.Cancelled."""


class _EscapeFilter:
    """Watches the GUI for Esc while a rebuild runs (a Qt event filter on the application)."""

    def __init__(self, on_escape):
        from PySide import QtCore

        class Filter(QtCore.QObject):
            def eventFilter(self, obj, event):
                if (event.type() == QtCore.QEvent.KeyPress
                        and event.key() == QtCore.Qt.Key_Escape):
                    on_escape()
                    return True  # the rebuild's, not the 3D view's
                return False

        self.filter = Filter()


class Progress:
    """FreeCAD's progress bar for one rebuild, as the ``progress`` callable of frep: returns
    False, so that frep stops and raises frep.Cancelled, once Esc was pressed or
    request_cancel() was called. Base.ProgressIndicator shows it (the console in freecadcmd,
    the status bar when it is FreeCAD's outermost job, where Esc asks to confirm); inside a
    document recompute, whose own indicator then counts objects, the GUI gets a bar of this
    rebuild in the status bar, and Esc is watched here, with the events handled every 0.1 s."""

    STEPS = 100

    def __init__(self, label):
        self.label = label
        self.steps = 0
        self.calls = 0
        self.cancelled = False
        self.indicator = None
        self.bar = None
        self.escape = None
        self.last_events = 0.0

    def __enter__(self):
        self.indicator = App.Base.ProgressIndicator()
        self.indicator.start(self.label, self.STEPS)
        if App.GuiUp:
            self._start_gui()
        return self

    def _start_gui(self):
        try:
            import FreeCADGui as Gui
            from PySide import QtGui

            app = QtGui.QApplication.instance()
            status = Gui.getMainWindow().statusBar()
            self.bar = QtGui.QProgressBar()
            self.bar.setRange(0, self.STEPS)
            self.bar.setFormat("%s %%p%% (Esc stops)" % self.label)
            self.bar.setMinimumWidth(260)
            status.addPermanentWidget(self.bar)
            self.escape = _EscapeFilter(self._on_escape)
            app.installEventFilter(self.escape.filter)
        except Exception:  # no main window (a GUI process driven by a script): the console's
            self.bar = None

    def _on_escape(self):
        self.cancelled = True

    def __exit__(self, *exc):
        self.indicator.stop()
        if self.escape is not None:
            from PySide import QtGui

            QtGui.QApplication.instance().removeEventFilter(self.escape.filter)
        if self.bar is not None:
            self.bar.hide()
            self.bar.deleteLater()
        _cancel["requested"] = False
        return False

    def __call__(self, fraction):
        import time

        self.calls += 1
        target = min(self.STEPS, int(float(fraction) * self.STEPS))
        try:
            # next(True) checks for Esc (and asks to confirm it) when this is FreeCAD's outermost
            # job: it raises once confirmed.
            while self.steps < target:
                self.indicator.next(True)
                self.steps += 1
        except Exception:
            self.cancelled = True
        if self.bar is not None:
            now = time.time()
            if now - self.last_events > 0.1:
                from PySide import QtGui

                self.last_events = now
                self.bar.setValue(target)
                QtGui.QApplication.processEvents()
        if self.cancelled or _cancel["requested"]:
            self.cancelled = True
            return False
        return True


def _with_progress(function, label, *args, **kwargs):
    """``function(*args, **kwargs)`` with a Progress bar when it takes one; a stop by Esc comes
    out as cancelled_error()."""
    if not takes_progress(function):
        return function(*args, **kwargs)
    with Progress(label) as progress:
        try:
            return function(*args, progress=progress, **kwargs)
        except Exception:
            if progress.cancelled:
                raise cancelled_error()("rebuild stopped (Esc); the last good shape is kept")
            raise


def body_solids(bodies, resolution, face_budget, mode="Auto", label="frep", tolerance=0.0):
    """One (solids, volume mm^3, area mm^2) per body: the exact or mesh-based BRep from libfrep
    when the module has it (mesh-based parts within ``tolerance`` mm of the true surface, 0 for
    libfrep's default, with ``resolution`` as the largest cell), else a mesh solid within the
    face budget. libfrep measures its BReps itself, adaptively: FreeCAD's fixed rule would take
    seconds more on a thread's swept faces.
    Shows FreeCAD's progress bar (``label``) when the module reports progress; Esc stops it
    (cancelled_error())."""
    if hasattr(frep, "to_brep"):
        out = []
        options = {"tolerance": tolerance} if tolerance > 0 else {}
        for b in _with_progress(frep.to_brep, label, bodies, mode=mode.lower(),
                                face_budget=face_budget, resolution=resolution, **options):
            shape = Part.Shape()
            shape.importBrepFromString(b["brep"], False)
            if not shape.Solids:
                raise RuntimeError("body %s: the BRep has no solid" % b["name"])
            out.append((list(shape.Solids), b["volume"], b["area"]))
        return out
    # Sewing in OCCT costs about 0.5 ms a face: keep this fallback's budget small. The face
    # budget is met by meshing coarser (triangles go as 1/cell^2), which keeps the mesher's
    # certified (closed, manifold, intersection-free) output; decimation is much slower.
    per_body = max(100, min(face_budget, 2000) // max(1, len(bodies)))
    out = []
    for b in bodies:
        v, t = _with_progress(frep.mesh, label, b.shape, resolution=resolution)
        cell = resolution
        for _ in range(2):
            if len(t) <= per_body or cell <= 0:
                break
            cell *= (len(t) / float(per_body)) ** 0.5
            try:
                v, t = frep.mesh(b.shape, resolution=cell)
            except ValueError:  # too coarse to see a thin part: keep the finer mesh
                break
        solids = _solids_from_mesh(v, t)
        out.append((solids, sum(s.Volume for s in solids), sum(s.Area for s in solids)))
    return out


PREFERENCES = "User parameter:BaseApp/Preferences/Mod/frep"


def preferences():
    """The workbench's preferences: AutoResolutionDivisions (a Resolution of 0 meshes at the
    part's largest side over this many cells; default 0, libfrep's own choice), FaceBudget and
    DefaultShapeMode (Auto, Exact or Mesh) of new features."""
    return App.ParamGet(PREFERENCES)


def effective_resolution(obj, bodies):
    """The feature's Resolution, or for 0 the part's largest side / AutoResolutionDivisions;
    0 when that preference is unset and libfrep picks the cell itself (1/40 of each meshed
    part's side, refined where that changes its volume or breaks it into pieces; the module
    without to_brep() meshes at 1/100)."""
    res = property_value(obj, "Resolution")
    if res > 0:
        return res
    divisions = preferences().GetInt("AutoResolutionDivisions", 0)
    if divisions <= 0:
        if hasattr(frep, "to_brep"):
            return 0.0
        divisions = 100
    lo, hi = frep.union(*[b.shape for b in bodies]).bounds()
    size = max(h - l for l, h in zip(lo, hi))
    return size / max(4, divisions) if 0 < size < float("inf") else 0.0


class FeatureBase:
    """The proxy shared by every frep feature: the common properties and the rebuild path.
    Subclasses implement ``model_bodies(obj)`` -> list of frep.Body."""

    TYPE = "base"

    def __init__(self, obj):
        self.version = VERSION
        obj.Proxy = self
        self._add_common_properties(obj)
        _give_units(obj)

    # -- properties -------------------------------------------------------------------------
    def _add_common_properties(self, obj):
        have = obj.PropertiesList
        if "FrepSchema" not in have:
            obj.addProperty("App::PropertyInteger", "FrepSchema", _GROUP_FREP,
                            "Schema version of this feature's properties (see migration.py)")
            obj.FrepSchema = SCHEMA
        if "FrepParameters" not in have:
            obj.addProperty("App::PropertyMap", "FrepParameters", _GROUP_FREP,
                            "Parameter name -> property name, fixed when the property was made")
        for name in ("FrepSchema", "FrepParameters"):
            obj.setEditorMode(name, ["ReadOnly", "Hidden"])
        if "Resolution" not in have:
            obj.addProperty("App::PropertyLength", "Resolution", _GROUP_FREP,
                            "Mesher cell for the mesh-based parts of the shape (the largest one "
                            "with a Tolerance), mm "
                            "(0: libfrep's choice, or the part's size / AutoResolutionDivisions when "
                            "that preference is set)")
        if "Tolerance" not in have:
            obj.addProperty("App::PropertyLength", "Tolerance", _GROUP_FREP,
                            "Largest distance of the mesh-based faces from the true surface, mm, "
                            "meshed adaptively (0: a mesh of Resolution cells, decimated)")
        if "FaceBudget" not in have:
            obj.addProperty("App::PropertyIntegerConstraint", "FaceBudget", _GROUP_FREP,
                            "Most planar faces the mesh-based parts of the shape may have")
            budget = preferences().GetInt("FaceBudget", 5000) or 5000
            obj.FaceBudget = (min(max(budget, 100), 200000), 100, 200000, 100)
        if "ShapeMode" not in have:
            obj.addProperty("App::PropertyEnumeration", "ShapeMode", _GROUP_FREP,
                            "Auto: exact BRep where the model is analytic, a mesh-based solid "
                            "elsewhere; Exact: refuse non-analytic models; Mesh: always a mesh")
            obj.ShapeMode = SHAPE_MODES
            default = preferences().GetString("DefaultShapeMode", "Auto")
            obj.ShapeMode = default if default in SHAPE_MODES else "Auto"
        if "Material" not in have:
            obj.addProperty("App::PropertyEnumeration", "Material", _GROUP_FREP,
                            "Material of every body (colour and density); '%s' keeps the "
                            "part's own" % MATERIAL_DEFAULT)
            obj.Material = [MATERIAL_DEFAULT] + [m.name for m in frep.materials()]
            obj.Material = MATERIAL_DEFAULT
        outputs = [(kind, name, doc) for name, (kind, _, doc) in OUTPUTS.items()]
        outputs.append(("App::PropertyString", "Error",
                        "The last rebuild error; empty when it succeeded"))
        for kind, name, doc in outputs:
            if name not in have:
                obj.addProperty(kind, name, _GROUP_FREP, doc)
                obj.setEditorMode(name, 1)  # read-only

    # -- rebuild ----------------------------------------------------------------------------
    def model_bodies(self, obj):
        raise NotImplementedError

    def bodies_with_material(self, obj):
        bodies = self.model_bodies(obj)
        name = getattr(obj, "Material", MATERIAL_DEFAULT)
        if name and name != MATERIAL_DEFAULT:
            mat = frep.material(name)
            bodies = [frep.Body(b.name, b.shape, mat) for b in bodies]
        return bodies

    def execute(self, obj):
        if getattr(self, "units_only", False):  # _give_units() applying its expressions
            return
        # Rebuild attempts since the proxy was made or read (not saved): what tests count.
        self.rebuilds = getattr(self, "rebuilds", 0) + 1
        try:
            bodies = self.bodies_with_material(obj)
            resolution = effective_resolution(obj, bodies)
            per_body = body_solids(bodies, resolution, int(obj.FaceBudget),
                                   getattr(obj, "ShapeMode", "Auto"), "frep: %s" % obj.Label,
                                   property_value(obj, "Tolerance"))
        except Exception as e:
            self._failed(obj, e)
            return
        solids = [s for group, _, _ in per_body for s in group]
        shape = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
        obj.Shape = shape
        mass = 0.0
        volume = 0.0
        density = 0.0
        for b, (_, v, _) in zip(bodies, per_body):
            volume += v
            if b.material is not None:
                mass += v * 1e-9 * b.material.density
                density = density or b.material.density
        # Internal units: mm^3, mm^2, kg, kg/mm^3.
        obj.Volume = volume
        obj.Area = sum(a for _, _, a in per_body)
        obj.Mass = mass
        obj.Density = density * 1e-9
        obj.Error = ""
        self._colors = [(b.material.color if b.material else None, sum(len(s.Faces) for s in g))
                        for b, (g, _, _) in zip(bodies, per_body)]

    def _failed(self, obj, error):
        """A rebuild that failed: the last good shape stays, Error holds the message in
        FreeCAD's words and the report view gets its first line. The feature is not raised
        into an error state, since FreeCAD 0.20 prints a Python traceback for that; so it is
        not rebuilt again until one of its inputs changes."""
        names = parameter_map(obj) if isinstance(self, PartFeature) else {}
        message = freecad_message(str(error), names)
        if (getattr(obj, "ShapeMode", "") == "Exact" and "no exact lowering" in message
                and "ShapeMode" not in message):
            message += "; set ShapeMode to Auto or Mesh"
        obj.Error = message
        line = message.splitlines()[0] if message else type(error).__name__
        App.Console.PrintError("%s: %s\n" % (obj.Label, line))
        if not isinstance(error, (ValueError, RuntimeError, OSError, cancelled_error())):
            # Not a frep refusal but a fault: its traceback goes to the log for a bug report.
            import traceback

            App.Console.PrintLog("".join(traceback.format_exception(error)))

    def face_colors(self):
        """(colour or None, face count) per body of the last rebuild, for the view provider."""
        return getattr(self, "_colors", [])

    def onDocumentRestored(self, obj):
        # Files without FrepSchema are schema 1 (see migration.py).
        schema = int(obj.FrepSchema) if "FrepSchema" in obj.PropertiesList else 1
        self._add_common_properties(obj)
        if schema > SCHEMA:
            App.Console.PrintWarning(
                "frep: %s was saved by a newer frep workbench (schema %d; this one reads up to "
                "%d): its properties are kept as they are\n" % (obj.Label, schema, SCHEMA))
            return
        self.migrate(obj, schema)
        obj.FrepSchema = SCHEMA
        self.version = SCHEMA
        _give_units(obj)

    def migrate(self, obj, schema):
        """Brings the properties of ``obj``, saved with schema version ``schema``, up to SCHEMA:
        here the float outputs of schemas 1 and 2 become quantities with the same value."""
        for name, (unit, factor) in migration.FLOAT_OUTPUTS.items():
            if (name not in obj.PropertiesList
                    or obj.getTypeIdOfProperty(name) != "App::PropertyFloat"):
                continue
            value = float(getattr(obj, name))
            obj.removeProperty(name)
            kind, _, doc = OUTPUTS[name]
            obj.addProperty(kind, name, _GROUP_FREP, doc)
            obj.setEditorMode(name, 1)
            setattr(obj, name, value * factor)
            _log_migration(obj, "%s %g %s is now a quantity" % (name, value, unit))

    # -- persistence: JSON-safe state, both protocols ---------------------------------------
    def _state(self):
        return {"type": self.TYPE, "version": getattr(self, "version", VERSION)}

    def _restore(self, state):
        if isinstance(state, dict):
            self.version = int(state.get("version", VERSION))
        else:
            self.version = VERSION

    def __getstate__(self):
        return self._state()

    def __setstate__(self, state):
        self._restore(state)

    def dumps(self):
        return self._state()

    def loads(self, state):
        self._restore(state)


class PartFeature(FeatureBase):
    """A catalogue part: one property per parameter, CamelCase and unit-typed."""

    TYPE = "part"

    def __init__(self, obj, part_name):
        self.part_name = part_name
        spec = part_spec(part_name)
        obj.addProperty("App::PropertyString", "FrepPart", _GROUP_FREP, "The catalogue part")
        obj.FrepPart = part_name
        obj.setEditorMode("FrepPart", 1)
        group = part_title(spec["name"])
        mapping = {}
        for p, prop in param_properties(spec):
            mapping[p["name"]] = add_param_property(obj, p, prop, group)
        super().__init__(obj)
        obj.FrepParameters = mapping

    def values(self, obj):
        """The part's parameter values from the properties (snake_case names); a parameter
        without a property takes the part's default."""
        spec = part_spec(self.part_name)
        mapping = parameter_map(obj)
        out = {}
        for p in spec["params"]:
            prop = mapping.get(p["name"])
            if prop is None or prop not in obj.PropertiesList:
                continue
            out[p["name"]] = parameter_value(obj, prop, p)
        return out

    def model_bodies(self, obj):
        return frep.part(self.part_name, **self.values(obj))

    def onDocumentRestored(self, obj):
        if not getattr(self, "part_name", None):
            self.part_name = obj.FrepPart
        super().onDocumentRestored(obj)

    def migrate(self, obj, schema):
        """The stored map parameter -> property (built by the schema 1 rule for a schema 1
        object), renamed parameters moved to their new names (keeping their property), and a
        property of a free name, at its default, for each parameter the part gained."""
        super().migrate(obj, schema)
        spec = part_spec(self.part_name)
        current = [p["name"] for p in spec["params"]]
        if schema < 2:
            mapping = migration.v1_map(self.part_name, current, obj.PropertiesList)
        else:
            mapping = parameter_map(obj)
        mapping, moved = migration.apply_renames(self.part_name, mapping, current)
        for old, new, prop, convert in moved:
            if convert is not None:
                setattr(obj, prop, convert(property_value(obj, prop)))
            _log_migration(obj, "parameter '%s' is now '%s'; its value stays in property %s"
                           % (old, new, prop))
        preferred = {p["name"]: prop for p, prop in param_properties(spec)}
        group = part_title(spec["name"])
        for p in spec["params"]:
            if p["name"] in mapping:
                continue
            taken = set(obj.PropertiesList) | set(mapping.values())
            prop = migration.free_property_name(preferred[p["name"]], p["name"], taken)
            mapping[p["name"]] = add_param_property(obj, p, prop, group)
            keep = migration.legacy_value(self.part_name, p)
            if keep is None:
                _log_migration(obj, "new parameter '%s' added as property %s = %g (its default)"
                               % (p["name"], prop, p["default"]))
            else:
                set_parameter(obj, prop, p, keep)
                shown = (lambda v: migration.choice_name(p["choices"], v)) if p.get("choices") \
                    else (lambda v: "%g" % v)
                _log_migration(obj, "new parameter '%s' added as property %s = %s (the document's "
                               "meaning; the default is %s)" % (p["name"], prop, shown(keep),
                                                                shown(p["default"])))
        if mapping != parameter_map(obj):
            obj.FrepParameters = mapping
        self._update_options(obj, spec, mapping)

    def _update_options(self, obj, spec, mapping):
        """Options as enumerations of the part's current choices: an integer property of an
        older schema becomes one set to the choice of its number; an enumeration gets the
        choices the part gained (keeping its choice, or the default when its choice is gone)."""
        for p in spec["params"]:
            prop = mapping.get(p["name"])
            if not p.get("choices") or prop not in obj.PropertiesList:
                continue
            names = migration.choice_names(p["choices"])
            if is_option(obj, prop):
                current = getattr(obj, prop)
                if list(obj.getEnumerationsOfProperty(prop)) == names:
                    continue
                setattr(obj, prop, names)
                keep = current if current in names else migration.choice_name(
                    p["choices"], p["default"])
                setattr(obj, prop, keep)
                if keep != current:
                    _log_migration(obj, "option %s: choice '%s' is gone, now '%s' (the default)"
                                   % (prop, current, keep))
                continue
            number = property_value(obj, prop)
            name = migration.choice_name(p["choices"], number)
            group = obj.getGroupOfProperty(prop)
            expression = [e for path, e in obj.ExpressionEngine if path.lstrip(".") == prop]
            if expression:
                obj.setExpression(prop, None)
            obj.removeProperty(prop)
            add_param_property(obj, p, prop, group or part_title(spec["name"]))
            if name is None:
                name = migration.choice_name(p["choices"], p["default"])
                _log_migration(obj, "option %s = %g is no choice; now '%s' (the default)"
                               % (prop, number, name))
            else:
                _log_migration(obj, "option %s %g is now the choice '%s'" % (prop, number, name))
            setattr(obj, prop, name)

    def _state(self):
        s = super()._state()
        s["part"] = self.part_name
        return s

    def _restore(self, state):
        super()._restore(state)
        self.part_name = state.get("part", "") if isinstance(state, dict) else ""


DEFAULT_FORMULA = """# a formula shape: any .frep text (see samples/README.md)
param r = 8 in [1, 50]   # mm: ball radius
export round_union(sphere(r), cylinder(r = r / 2, h = 2 * r), radius = 1) as "shape"
"""


def parse_formula(text):
    """frep.parse of a formula text; a text without an ``export`` statement is one shape
    expression (``sphere(5) | box(4, 4, 20)``)."""
    import re

    if not re.search(r"\bexport\b", text):
        text = "export " + text.strip() + ' as "shape"'
    return frep.parse(text, "<formula>", allow_files=False)


class FormulaFeature(FeatureBase):
    """A shape from .frep text (edited in a task panel that shows parse errors inline)."""

    TYPE = "formula"

    def __init__(self, obj, text=DEFAULT_FORMULA):
        obj.addProperty("App::PropertyString", "Text", _GROUP_FREP, "The .frep text of the shape")
        obj.Text = text
        super().__init__(obj)

    def model_bodies(self, obj):
        return list(parse_formula(obj.Text).bodies)


class BooleanFeature(FeatureBase):
    """A boolean or blend of the frep models of two frep features (not of their BReps)."""

    TYPE = "boolean"

    def __init__(self, obj, operation="Union"):
        obj.addProperty("App::PropertyLink", "Base", _GROUP_FREP, "The first frep feature")
        obj.addProperty("App::PropertyLink", "Tool", _GROUP_FREP, "The second frep feature")
        obj.addProperty("App::PropertyEnumeration", "Operation", _GROUP_FREP,
                        "How the two models combine")
        obj.Operation = list(OPERATIONS)
        obj.Operation = operation
        obj.addProperty("App::PropertyLength", "Radius", _GROUP_FREP,
                        "Blend radius or reach, mm (blends only)")
        obj.Radius = 1.0
        super().__init__(obj)

    def model_bodies(self, obj):
        for link in ("Base", "Tool"):
            if not is_frep_feature(getattr(obj, link)):
                raise ValueError("%s: %s must be a frep feature" % (obj.Label, link))
        a = placed_bodies(obj.Base)
        b = placed_bodies(obj.Tool)
        op, needs_radius = OPERATIONS[obj.Operation]
        radius = property_value(obj, "Radius")
        if needs_radius and radius <= 0:
            raise ValueError("%s: Radius = %g is out of range; valid: Radius > 0" % (obj.Label, radius))
        shape = op(frep.union(*[x.shape for x in a]), frep.union(*[x.shape for x in b]), radius)
        return [frep.Body(obj.Operation.lower(), shape, a[0].material)]


class ViewProviderFrep:
    """View provider of frep features: icon, material colours per body, task panel editing."""

    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        self.Object = vobj.Object

    def getIcon(self):
        obj = getattr(self, "Object", None)
        proxy = getattr(obj, "Proxy", None)
        kind = getattr(proxy, "TYPE", "part")
        if kind == "part":
            return icon("part_%s" % getattr(proxy, "part_name", ""), "part")
        if kind == "boolean" and obj is not None:
            return icon("op_%s" % obj.Operation, "boolean")
        return icon({"formula": "formula", "boolean": "boolean"}.get(kind, "part"))

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        if obj is not None and "Base" in obj.PropertiesList:
            return [o for o in (obj.Base, obj.Tool) if o is not None]
        return []

    def updateData(self, obj, prop):
        if prop != "Shape" or not is_frep_feature(obj):
            return
        colors = obj.Proxy.face_colors()
        known = [c for c, _ in colors if c is not None]
        if not known:
            return
        vobj = obj.ViewObject
        if len(set(known)) == 1:
            vobj.ShapeColor = tuple(known[0])
            return
        default = tuple(vobj.ShapeColor[:3])
        diffuse = []
        for c, n in colors:
            diffuse += [tuple(c) if c is not None else default] * n
        if len(diffuse) == len(obj.Shape.Faces):
            vobj.DiffuseColor = diffuse

    def onChanged(self, vobj, prop):
        pass

    def setEdit(self, vobj, mode=0):
        kind = getattr(vobj.Object.Proxy, "TYPE", "")
        if mode != 0 or kind not in ("formula", "part"):
            return None
        import FreeCADGui as Gui

        from . import taskpanel

        panel = taskpanel.FormulaPanel if kind == "formula" else taskpanel.PartPanel
        Gui.Control.showDialog(panel(vobj.Object))
        return True

    def unsetEdit(self, vobj, mode=0):
        return None

    def doubleClicked(self, vobj):
        if getattr(vobj.Object.Proxy, "TYPE", "") in ("formula", "part"):
            import FreeCADGui as Gui

            Gui.ActiveDocument.setEdit(vobj.Object.Name, 0)
            return True
        return False

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None


def _new_object(doc, name):
    obj = doc.addObject("Part::FeaturePython", name)
    return obj


def _attach_view(obj):
    if App.GuiUp and obj.ViewObject is not None:
        ViewProviderFrep(obj.ViewObject)


def make_part(doc, part_name, **params):
    """A PartFeature of ``part_name`` in ``doc`` with ``params`` (snake_case or CamelCase)."""
    part_spec(part_name)  # an unknown part fails before an object is made
    obj = _new_object(doc, "".join(w.capitalize() for w in part_name.split("_")))
    PartFeature(obj, part_name)
    names = parameter_map(obj)
    by_prop = {names[p["name"]]: p for p in part_spec(part_name)["params"] if p["name"] in names}
    for key, value in params.items():
        prop = names.get(key, key if key in by_prop else None)
        if prop is None:
            doc.removeObject(obj.Name)
            raise ValueError("part %s has no parameter '%s'; valid: %s"
                             % (part_name, key, ", ".join(names) or "none"))
        try:
            set_parameter(obj, prop, by_prop[prop], value)
        except ValueError:
            doc.removeObject(obj.Name)
            raise
    _attach_view(obj)
    return obj


def make_formula(doc, text=DEFAULT_FORMULA, name="Formula"):
    """A FormulaFeature in ``doc`` with the .frep ``text``."""
    obj = _new_object(doc, name)
    FormulaFeature(obj, text)
    _attach_view(obj)
    return obj


def make_boolean(doc, operation, base, tool, radius=1.0, name=None):
    """A BooleanFeature ``operation`` of the frep features ``base`` and ``tool``."""
    if operation not in OPERATIONS:
        raise ValueError("unknown operation '%s'; valid: %s" % (operation, ", ".join(OPERATIONS)))
    for o in (base, tool):
        if not is_frep_feature(o):
            raise ValueError("%s is not a frep feature" % getattr(o, "Label", o))
    obj = _new_object(doc, name or operation)
    BooleanFeature(obj, operation)
    obj.Base = base
    obj.Tool = tool
    obj.Radius = radius
    _attach_view(obj)
    if App.GuiUp:
        for o in (base, tool):
            if o.ViewObject is not None:
                o.ViewObject.Visibility = False
    return obj


def export(objects, path, resolution=0.0):
    """Writes the bodies of frep features (placed) to ``path``; see freecad.frep.export."""
    bodies = []
    for o in objects:
        if not is_frep_feature(o):
            raise ValueError("%s is not a frep feature" % getattr(o, "Label", o))
        for b in placed_bodies(o):
            mat = getattr(o, "Material", MATERIAL_DEFAULT)
            m = b.material if mat == MATERIAL_DEFAULT else frep.material(mat)
            name = b.name if len(objects) == 1 else "%s_%s" % (o.Name.lower(), b.name)
            bodies.append(frep.Body(name, b.shape, m))
    if not bodies:
        raise ValueError("export: nothing to export")
    if path.lower().endswith(".scad") and hasattr(frep, "write_openscad"):
        return frep.write_openscad(path, bodies, resolution=resolution)
    return frep.export(path, bodies, resolution=resolution)
