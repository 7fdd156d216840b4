# SPDX-License-Identifier: MIT
"""Tests of the Python module frep with the interpreter FreeCAD embeds (/usr/bin/python3):
volumes through mass properties against analytic values, the parts catalogue, errors."""

import math
import os
import sys
import tempfile
import unittest

import numpy as np

import frep


def mesh_volume(shape, resolution):
    v, t = frep.mesh(shape, resolution=resolution)
    return frep.mass_properties((v, t)).volume


class NodeKindTableTest(unittest.TestCase):
    def test_every_kind_of_the_table_is_a_builder(self):
        kinds = frep.node_kinds()
        self.assertGreaterEqual(len(kinds), 40)
        for k in kinds:
            self.assertTrue(callable(getattr(frep, k["name"], None)), k["name"])

    def test_builder_defaults_and_docs_come_from_the_table(self):
        table = {k["name"]: k for k in frep.node_kinds()}
        angle = next(p for p in table["polar_array"]["params"] if p["name"] == "angle")
        self.assertEqual(angle["default"], 360.0)
        self.assertEqual(angle["range"], "(0, 360] deg")
        # Four copies spread over the default angle: a full circle, so the copy at 270 deg
        # exists (a smaller default would leave that quadrant empty).
        ring = frep.polar_array(frep.translate(frep.sphere(1), 5, 0, 0), 4)
        self.assertTrue(ring.contains(0, -5, 0))
        self.assertIn(table["sphere"]["doc"].split()[0], frep.sphere.__doc__.lower())
        self.assertIn("(0, inf) mm", frep.sphere.__doc__)
        r = next(p for p in table["sphere"]["params"] if p["name"] == "r")
        self.assertIsNone(r["default"])

    def test_a_kind_without_a_builder_is_called_through_the_table(self):
        # offset and shell have no hand-written binding: shapes first, then the parameters in
        # table order or by name, checked against the table's ranges.
        for grown in (frep.offset(frep.sphere(5), 1), frep.offset(frep.sphere(5), d=1)):
            self.assertTrue(grown.contains(0, 0, 5.9))
            self.assertFalse(grown.contains(0, 0, 6.1))
        wall = frep.shell(frep.sphere(5), 0.5)
        self.assertTrue(wall.contains(0, 0, 4.7))
        self.assertFalse(wall.contains(0, 0, 4.3))
        with self.assertRaisesRegex(ValueError, "offset: d is missing"):
            frep.offset(frep.sphere(5))
        with self.assertRaisesRegex(ValueError, r"shell: t = 0 is out of range; valid: \(0, inf\) mm"):
            frep.shell(frep.sphere(5), 0)
        with self.assertRaisesRegex(ValueError, "no parameter called 'radius'"):
            frep.offset(frep.sphere(5), radius=1)

    def test_exporter_support_is_listed(self):
        table = {k["name"]: k for k in frep.node_kinds()}
        self.assertEqual(table["sphere"]["step"], "yes")
        self.assertEqual(table["sphere"]["openscad"], "yes")
        self.assertEqual(table["quadric"]["step"], "checked")
        self.assertEqual(table["implicit"]["openscad"], "no")
        # R-functions are the same solids as the sharp booleans: native in both.
        self.assertEqual(table["r_union"]["step"], "yes")
        self.assertEqual(table["r_union"]["openscad"], "yes")


class MeshTest(unittest.TestCase):
    def test_mesh_arrays_have_numpy_shapes(self):
        v, t = frep.mesh(frep.sphere(5), resolution=0.5)
        self.assertEqual(v.dtype, np.float64)
        self.assertEqual(v.shape[1], 3)
        self.assertEqual(t.shape[1], 3)
        self.assertEqual(t.dtype, np.uint32)
        self.assertLess(int(t.max()), len(v))
        # Every vertex lies on the sphere, within a fraction of the cell size.
        r = np.linalg.norm(v, axis=1)
        self.assertLess(float(np.abs(r - 5).max()), 0.1)
        self.assertTrue(frep.validate(v, t)["valid"])

    def test_mesh_within_a_tolerance(self):
        # Every point of every triangle within the tolerance of the sphere |p| = 5, measured
        # here on the triangles' centroids and edge midpoints, in far fewer triangles than the
        # uniform mesh at the cell that would be needed for it.
        v, t = frep.mesh(frep.sphere(5), tolerance=0.01)
        self.assertTrue(frep.validate(v, t)["valid"])
        a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
        for q in ((a + b + c) / 3, (a + b) / 2, (b + c) / 2, (c + a) / 2):
            self.assertLess(float(np.abs(np.linalg.norm(q, axis=1) - 5).max()), 0.01)
        self.assertLess(len(t), 5000)
        for bad in (0.0, -1.0, float("nan"), 11.0):
            if bad == 0.0:
                continue  # 0 means uniform meshing
            with self.assertRaises(ValueError) as e:
                frep.mesh(frep.sphere(5), tolerance=bad)
            self.assertIn("tolerance", str(e.exception))

    def test_sphere_volume_matches_analytic(self):
        vol = mesh_volume(frep.sphere(10), 0.5)
        exact = 4.0 / 3.0 * math.pi * 1000
        self.assertAlmostEqual(vol / exact, 1.0, delta=0.01)

    def test_tube_volume_from_difference(self):
        tube = frep.cylinder(10, 20) - frep.translate(frep.cylinder(6, 30), 0, 0, -5)
        exact = math.pi * (100 - 36) * 20
        self.assertAlmostEqual(mesh_volume(tube, 0.4) / exact, 1.0, delta=0.01)

    def test_mass_uses_density(self):
        p = frep.mass_properties(frep.box(10, 20, 30), density=7850, resolution=1.0)
        self.assertAlmostEqual(p.volume, 6000, delta=6)
        self.assertAlmostEqual(p.mass, 6000e-9 * 7850, delta=0.01 * p.mass)
        self.assertLess(np.linalg.norm(p.centroid), 1e-6 * 30 + 1e-3)

    def test_decimate_keeps_budget_and_volume(self):
        v, t = frep.mesh(frep.sphere(10), resolution=0.5)
        v2, t2 = frep.decimate(v, t, target_triangles=2000, max_error=0.2)
        self.assertLessEqual(len(t2), 2000)
        self.assertAlmostEqual(frep.mass_properties((v2, t2)).volume /
                               frep.mass_properties((v, t)).volume, 1.0, delta=0.02)

    def test_write_and_read_mesh(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "box.stl")
            frep.write_mesh(path, frep.box(4, 6, 8), 0.5)
            v, t = frep.read_mesh(path)
            lo, hi = v.min(axis=0), v.max(axis=0)
            np.testing.assert_allclose(hi - lo, [4, 6, 8], atol=0.05)


class ModelTest(unittest.TestCase):
    def test_operators_and_field_values(self):
        s = frep.sphere(10) | frep.translate(frep.sphere(5), 12, 0, 0)
        self.assertEqual(s.kind, "union")
        self.assertLess(s.value(0, 0, 0), 0)
        self.assertGreater(s.value(0, 0, 11), 0)
        values = s.values(np.array([[0.0, 0, 0], [16, 0, 0], [0, 0, 20]]))
        self.assertTrue(values[0] < 0 and values[1] < 0 and values[2] > 0)
        (lo, hi) = (frep.sphere(10) - frep.sphere(4)).bounds()
        self.assertLessEqual(hi[0], 10.5)

    def test_formula_shape_matches_primitive(self):
        f = frep.sqrt(frep.x * frep.x + frep.y ** 2 + frep.z * frep.z) - 7
        s = frep.implicit(f, ((-8, -8, -8), (8, 8, 8)))
        exact = 4.0 / 3.0 * math.pi * 343
        self.assertAlmostEqual(mesh_volume(s, 0.35) / exact, 1.0, delta=0.015)

    def test_parse_overrides_parameters(self):
        text = "param r = 5 in [1, 20]  # mm: radius\nexport sphere(r) as \"ball\"\n"
        f = frep.parse(text, r=7)
        self.assertEqual(f.bodies[0].name, "ball")
        self.assertEqual(f.params[0]["value"], 7)
        self.assertAlmostEqual(mesh_volume(f.shape, 0.35) / (4 / 3 * math.pi * 343), 1, delta=0.015)

    def test_round_trip_through_frep_text(self):
        s = frep.round_union(frep.box(10, 10, 2), frep.cylinder(2, 8), 1.0)
        back = frep.parse(s.to_frep("m")).shape
        self.assertTrue(back.equals(s))


class ErrorTest(unittest.TestCase):
    def test_bad_builder_parameter_is_value_error_with_range(self):
        with self.assertRaises(ValueError) as cm:
            frep.sphere(-1)
        self.assertIn("r = -1", str(cm.exception))
        self.assertIn("valid", str(cm.exception))

    def test_parse_error_names_line_and_column(self):
        # Each text marks where its error is: the place is counted from the text itself (lines
        # and columns from 1), and the message shows that line with a caret under the column.
        cases = [
            ("export sphere(\n", None),  # ends inside the call: line 2, column 1
            ("param a = 1\nexport sphere(a) + @ as \"x\"\n", "@"),
            ("export sphere(2 as \"b\"\n", "as"),
            ("param a = 1\n\n  export sphre(a) as \"x\"\n", "sphre"),
        ]
        for text, token in cases:
            offset = len(text) if token is None else text.index(token)
            line = text.count("\n", 0, offset) + 1
            column = offset - (text.rfind("\n", 0, offset) + 1) + 1
            with self.subTest(text=text):
                with self.assertRaises(ValueError) as cm:
                    frep.parse(text, "bad.frep")
                message = str(cm.exception)
                self.assertTrue(message.startswith("bad.frep:%d:%d: error: " % (line, column)),
                                message)
                shown = text.split("\n")[line - 1]
                self.assertEqual(message.split("\n")[-2:], [shown, " " * (column - 1) + "^"])

    def test_missing_file_is_io_error(self):
        with self.assertRaises(IOError):
            frep.load("/nonexistent/x.frep")

    def test_unknown_part_lists_valid(self):
        with self.assertRaises(ValueError) as cm:
            frep.part("no_such_part")
        self.assertIn("valid:", str(cm.exception))

    def test_override_out_of_range(self):
        # The message names the parameter with the value given and the declared range, at the
        # parameter's declaration (line 1, column 7 of the text).
        text = "param r = 5 in [1, 20]\nexport sphere(r) as \"b\"\n"
        with self.assertRaises(ValueError) as cm:
            frep.parse(text, r=50)
        self.assertEqual(str(cm.exception),
                         "<input>:1:%d: r = 50 is out of range; valid: [1, 20]"
                         % (text.index("r =") + 1))


@unittest.skipUnless(hasattr(frep, "to_brep"), "module built without the STEP exporter")
class BrepTest(unittest.TestCase):
    def test_cylinder_lowers_exactly(self):
        (b,) = frep.to_brep(frep.cylinder(3, 10) - frep.box(2, 2, 30))
        self.assertTrue(b["exact"])
        self.assertEqual(b["solids"], 1)
        self.assertAlmostEqual(b["volume"], math.pi * 9 * 10 - 4 * 10, delta=1e-6 * b["volume"])
        area = 2 * math.pi * 3 * 10 + 8 * 10 + 2 * (math.pi * 9 - 4)
        self.assertAlmostEqual(b["area"], area, delta=1e-6 * area)
        self.assertIn("CASCADE Topology", b["brep"])  # OCCT BREP text

    def test_mesh_based_body_within_a_tolerance(self):
        # A sphere r = 5 meshed within 0.05 mm: the measured deviation is within the tolerance,
        # the volume within area x tolerance of 4/3 pi r^3, and a finer tolerance takes more
        # faces. A tolerance above the model's size is refused, naming the parameter.
        exact = 4 / 3 * math.pi * 125
        (coarse,) = frep.to_brep(frep.sphere(5), mode="mesh", tolerance=0.05)
        self.assertFalse(coarse["exact"])
        self.assertEqual(coarse["solids"], 1)
        self.assertLessEqual(coarse["mesh_error"], 0.05)
        self.assertAlmostEqual(coarse["volume"], exact, delta=4 * math.pi * 25 * 0.05)
        (fine,) = frep.to_brep(frep.sphere(5), mode="mesh", tolerance=0.01)
        self.assertLessEqual(fine["mesh_error"], 0.01)
        self.assertGreater(fine["faces"], coarse["faces"])
        with self.assertRaises(ValueError) as e:
            frep.to_brep(frep.sphere(5), mode="mesh", tolerance=1000)
        self.assertIn("tolerance", str(e.exception))

    def test_step_file_has_one_product_per_body(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "two.step")
            frep.export(path, [frep.Body("a", frep.cylinder(2, 5)),
                               frep.Body("b", frep.translate(frep.box(2, 2, 2), 10, 0, 0))])
            text = open(path, encoding="latin-1").read()
            self.assertIn("'a'", text)
            self.assertIn("'b'", text)


class PartsTest(unittest.TestCase):
    def test_catalogue_entries_are_complete(self):
        parts = frep.parts()
        self.assertGreater(len(parts), 0)
        for p in parts:
            self.assertTrue(p["name"] and p["description"], p["name"])
            for q in p["params"]:
                self.assertLessEqual(q["lo"], q["default"], (p["name"], q["name"]))
                self.assertLessEqual(q["default"], q["hi"], (p["name"], q["name"]))
                # Millimetres and degrees at every interface (DESIGN.md); counts, choices and
                # ratios have no unit.
                self.assertIn(q["unit"], ("mm", "deg", ""), (p["name"], q["name"]))
                if q["integer"]:
                    self.assertEqual(q["unit"], "", (p["name"], q["name"]))
                if q["name"].endswith("angle") or q["name"] == "phase":
                    self.assertEqual(q["unit"], "deg", (p["name"], q["name"]))
                if q["name"] in ("d", "D", "B", "length", "bore", "module", "pitch", "thickness"):
                    self.assertEqual(q["unit"], "mm", (p["name"], q["name"]))

    def test_every_part_builds_and_meshes_inside_its_bounds(self):
        # The mesher's grid reaches two cells past the bounds, so a margin of cells would pass
        # even where the bounds cut the solid (the mesh is then capped 1.5 cells out). Without
        # sharpening every vertex lies on a grid edge at the surface, at most 1e-3 of an edge
        # past it (crossings keep that far from the grid points): the surface, hence every
        # vertex, must be inside the bounds to that much.
        for p in frep.parts():
            with self.subTest(part=p["name"]):
                bodies = frep.part(p["name"])
                self.assertGreater(len(bodies), 0)
                shape = frep.union(*[b.shape for b in bodies])
                lo, hi = np.array(shape.bounds()[0]), np.array(shape.bounds()[1])
                h = (hi - lo).max() / 40
                v, t = frep.mesh(shape, resolution=h, sharp_features=False)
                volume = frep.mass_properties((v, t)).volume
                self.assertGreater(volume, 0)
                self.assertLessEqual(volume, np.prod(hi - lo))
                slack = 2e-3 * h
                self.assertTrue(np.all(v.min(axis=0) >= lo - slack), (v.min(axis=0) - lo) / h)
                self.assertTrue(np.all(v.max(axis=0) <= hi + slack), (v.max(axis=0) - hi) / h)

    def test_out_of_range_part_parameter_names_it(self):
        for p in frep.parts():
            if not p["params"]:
                continue
            q = p["params"][0]
            with self.subTest(part=p["name"]):
                with self.assertRaises(ValueError) as cm:
                    frep.part(p["name"], **{q["name"]: q["hi"] + 1 + abs(q["hi"])})
                self.assertIn(q["name"], str(cm.exception))
                self.assertIn("out of range", str(cm.exception))

    def test_parameter_descriptors_keep_their_keys_and_list_choices(self):
        spec = {p["name"]: p for p in frep.parts()}
        cage = {q["name"]: q for q in spec["ball_bearing"]["params"]}["cage"]
        # The keys the FreeCAD workbench reads, plus the choices and the declaration's place.
        for key in ("name", "default", "value", "lo", "hi", "unit", "doc", "integer"):
            self.assertIn(key, cage)
        # As the bearing documents its cage: 0 none, 1 POM, 2 brass.
        self.assertEqual(cage["choices"], {"none": 0, "pom": 1, "brass": 2})
        self.assertEqual(list(cage["choices"]), ["none", "pom", "brass"])
        self.assertTrue(cage["integer"])
        self.assertEqual((cage["lo"], cage["hi"]), (0, 2))
        self.assertEqual(cage["where"], "")
        chain = {q["name"]: q for q in spec["roller_chain"]["params"]}["chain"]
        self.assertEqual(chain["choices"],
                         {"05B": 1, "06B": 2, "08B": 3, "08A": 4, "10A": 5, "12A": 6})
        teeth = {q["name"]: q for q in spec["spur_gear"]["params"]}["teeth"]
        self.assertEqual(teeth["choices"], {})

    def test_choice_by_name_or_index_builds_the_same_part(self):
        def volume(bodies):
            return mesh_volume(frep.union(*[b.shape for b in bodies]), 0.5)

        by_name = frep.part("rivet", head="countersunk")
        by_index = frep.part("rivet", head=2)
        self.assertAlmostEqual(volume(by_name), volume(by_index), places=9)
        self.assertNotAlmostEqual(volume(by_name), volume(frep.part("rivet", head=0)), places=3)
        bearing = frep.part("ball_bearing", cage="brass", ball_material="silicon_nitride")
        names = {b.name: b for b in bearing}
        self.assertEqual(names["cage"].material.name, "brass")
        self.assertEqual(names["ball_1"].material.name, "silicon_nitride")
        self.assertNotIn("cage", {b.name for b in frep.part("ball_bearing", cage="none")})

    def test_bearing_sizes_are_the_iso_15_table(self):
        sizes = {b["trade_size"]: b for b in frep.bearing_sizes()}
        # ISO 15 boundary dimensions d x D x B (mm), from the standard's tables.
        for trade, dims in {608: (8, 22, 7), 6000: (10, 26, 8), 6204: (20, 47, 14),
                            6005: (25, 47, 12), 6310: (50, 110, 27)}.items():
            self.assertEqual((sizes[trade]["d"], sizes[trade]["D"], sizes[trade]["B"]), dims)
        # Every size is one part ball_bearing builds (its model; no meshing).
        for trade in sizes:
            self.assertGreater(len(frep.part("ball_bearing", trade_size=trade)), 2)
        with self.assertRaises(ValueError):
            frep.part("ball_bearing", trade_size=6011)
        self.assertNotIn(6011, sizes)

    def test_unknown_choice_names_the_valid_ones(self):
        with self.assertRaises(ValueError) as cm:
            frep.part("ball_bearing", cage="steel")
        self.assertEqual(str(cm.exception),
                         "part ball_bearing: cage = 'steel' is not a choice; valid: none (0), "
                         "pom (1), brass (2)")
        with self.assertRaises(ValueError) as cm:
            frep.part("ball_bearing", cage=3)
        self.assertIn("cage = 3 is out of range; valid: none (0), pom (1), brass (2)",
                      str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            frep.part("rivet", d="big")
        self.assertIn("d: expected a number", str(cm.exception))

    def test_materials(self):
        steel = frep.material("steel")
        self.assertGreater(steel.density, 7000)
        self.assertLess(steel.density, 8100)
        with self.assertRaises(ValueError):
            frep.material("unobtainium")


if __name__ == "__main__":
    print("frep module:", frep.__file__, "python", sys.version.split()[0])
    unittest.main(verbosity=1)
