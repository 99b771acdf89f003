"""The workbench's tests without the GUI, run by `freecadcmd -t TestIBL` (and ctest): a FreeCAD
document becomes the right ibl.Scene (triangles, normals, placements in metres with Y up,
colours, visibility), a view's camera the right ibl.Camera, and a render of a box on a slab under
a probe with one bright light has the box's shadow on the side away from the light."""

import math
import os
import tempfile
import unittest

import numpy as np

import FreeCAD as App
import Part

import ibl
from freecad_ibl import camera, light_setup, render, scene, units
from freecad_ibl.preferences import Preferences


def add_box(doc, name, size, at=(0, 0, 0), rotation=None):
    box = doc.addObject("Part::Box", name)
    box.Length, box.Width, box.Height = size
    box.Placement = App.Placement(App.Vector(*at), rotation or App.Rotation())
    return box


class DocumentTest(unittest.TestCase):
    def setUp(self):
        self.doc = App.newDocument("IBLTest")

    def tearDown(self):
        App.closeDocument(self.doc.Name)

    def assert_bounds(self, the_scene, low, high):
        """The scene's bounds, in metres in libibl's frame."""
        b = the_scene.bounds()
        np.testing.assert_allclose(b.min, low, atol=1e-6)
        np.testing.assert_allclose(b.max, high, atol=1e-6)


class SceneFromDocument(DocumentTest):
    def test_a_box_is_twelve_triangles_with_outward_unit_normals(self):
        add_box(self.doc, "Box", (1000, 2000, 3000))
        self.doc.recompute()
        s = scene.SceneBuilder().build(self.doc)
        self.assertEqual(s.triangle_count(), 12)
        centre = np.array([0.5, 1.5, -1.0])  # the box's centre in metres, Y up
        for mesh in s.meshes:
            p, n = np.asarray(mesh.positions), np.asarray(mesh.normals)
            np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-6)
            # Outward: along the normal, away from the centre.
            self.assertTrue(np.all(np.einsum("ij,ij->i", p - centre, n) > 0))

    def test_a_placed_part_lands_where_its_placement_says_in_metres_y_up(self):
        turn = App.Rotation(App.Vector(0, 0, 1), 90)  # about FreeCAD's Z, libibl's Y
        add_box(self.doc, "Box", (1000, 1000, 1000), at=(2000, 3000, 500), rotation=turn)
        self.doc.recompute()
        # Turned 90 degrees about Z the box spans x 1000..2000, y 3000..4000 mm, z 500..1500.
        self.assert_bounds(scene.SceneBuilder().build(self.doc), (1.0, 0.5, -4.0), (2.0, 1.5, -3.0))

    def test_a_yellow_face_is_yellow_and_transparency_is_opacity(self):
        add_box(self.doc, "Box", (1000, 1000, 1000))
        self.doc.recompute()
        yellow, grey = (1.0, 1.0, 0.0), (0.5, 0.5, 0.5)
        faces = [grey] * 6
        faces[5] = yellow  # the top face
        s = scene.SceneBuilder().build(self.doc, look=lambda obj: scene.ObjectLook(grey, faces, 40))
        by_colour = {tuple(round(c, 4) for c in s.materials[m.material].diffuse): m for m in s.meshes}
        top = by_colour[tuple(round(units.linear(c), 4) for c in yellow)]
        self.assertEqual(top.triangle_count, 2)
        np.testing.assert_allclose(np.asarray(top.positions)[:, 1], 1.0)  # at the top, y = 1 m
        self.assertAlmostEqual(units.linear(0.5), 0.21404, places=4)
        for m in s.materials:
            self.assertAlmostEqual(m.opacity, 0.6)

    def test_a_mesh_feature_is_its_facets_at_its_placement(self):
        import Mesh

        feature = self.doc.addObject("Mesh::Feature", "Mesh")
        feature.Mesh = Mesh.createBox(1000, 1000, 1000)  # centred on the origin
        feature.Placement.Base = App.Vector(0, 0, 2000)
        self.doc.recompute()
        s = scene.SceneBuilder().build(self.doc)
        self.assertEqual(s.triangle_count(), 12)
        self.assert_bounds(s, (-0.5, 1.5, -0.5), (0.5, 2.5, 0.5))

    def test_an_object_inside_a_moved_part_lands_at_its_global_placement(self):
        part = self.doc.addObject("App::Part", "Part")
        part.Placement = App.Placement(App.Vector(10000, 0, 0), App.Rotation(App.Vector(0, 0, 1), 90))
        box = add_box(self.doc, "Box", (1000, 2000, 500), at=(1000, 0, 0))
        part.addObject(box)
        self.doc.recompute()
        # The part turns the box 90 degrees about Z, then moves it 10 m along X: x 8000..10000,
        # y 1000..2000 mm, z 0..500.
        self.assert_bounds(scene.SceneBuilder().build(self.doc), (8.0, 0.0, -2.0), (10.0, 0.5, -1.0))

    def test_a_shiny_material_keeps_its_highlight_and_a_plain_one_gets_a_dielectrics(self):
        add_box(self.doc, "Plain", (1000, 1000, 1000))
        add_box(self.doc, "Shiny", (1000, 1000, 1000), at=(3000, 0, 0))
        self.doc.recompute()
        looks = {"Plain": scene.ObjectLook(),
                 "Shiny": scene.ObjectLook(specular=(1.0, 1.0, 1.0), shininess=0.5 * 128)}
        s = scene.SceneBuilder().build(self.doc, look=lambda obj: looks[obj.Name])
        by_name = {m.name: s.materials[m.material] for m in s.meshes}
        np.testing.assert_allclose(by_name["Plain"].specular, scene.DEFAULT_SPECULAR, rtol=1e-6)
        self.assertEqual(by_name["Plain"].shininess, scene.DEFAULT_SHININESS)
        self.assertEqual(tuple(by_name["Shiny"].specular), (1.0, 1.0, 1.0))
        self.assertEqual(by_name["Shiny"].shininess, 64.0)

    def test_hidden_objects_and_containers_are_left_out(self):
        add_box(self.doc, "Shown", (1000, 1000, 1000))
        hidden = add_box(self.doc, "Hidden", (1000, 1000, 1000), at=(5000, 0, 0))
        hidden.Visibility = False
        self.doc.recompute()
        s = scene.SceneBuilder().build(self.doc)
        self.assertEqual(s.triangle_count(), 12)
        self.assertLess(s.bounds().max[0], 1.5)

    def test_nothing_visible_is_an_error_naming_the_document(self):
        add_box(self.doc, "Box", (1000, 1000, 1000)).Visibility = False
        self.doc.recompute()
        with self.assertRaisesRegex(ibl.Error, "IBLTest: nothing visible"):
            scene.SceneBuilder().build(self.doc)

    def test_an_unchanged_object_is_not_tessellated_again(self):
        box = add_box(self.doc, "Box", (1000, 1000, 1000))
        cylinder = self.doc.addObject("Part::Cylinder", "Cylinder")
        cylinder.Radius, cylinder.Height = 300, 1000
        cylinder.Placement.Base = App.Vector(3000, 0, 0)
        self.doc.recompute()
        builder = scene.SceneBuilder()
        builder.build(self.doc)
        self.assertEqual(builder.tessellated, 2)
        builder.build(self.doc)
        self.assertEqual(builder.tessellated, 0)
        box.Length = 2000
        self.doc.recompute()
        builder.build(self.doc)
        self.assertEqual(builder.tessellated, 1)

    def test_a_cylinders_normals_point_away_from_its_axis(self):
        cylinder = self.doc.addObject("Part::Cylinder", "Cylinder")
        cylinder.Radius, cylinder.Height = 500, 1000
        # Laid on its side along FreeCAD's X and moved: the normals must follow the placement.
        cylinder.Placement = App.Placement(App.Vector(1000, 2000, 3000), App.Rotation(App.Vector(0, 1, 0), 90))
        self.doc.recompute()
        s = scene.SceneBuilder().build(self.doc, tolerance_mm=1.0)
        axis_point = np.array(units.point((0, 2000, 3000)))  # the axis runs along x
        for mesh in s.meshes:
            p, n = np.asarray(mesh.positions), np.asarray(mesh.normals)
            radial = p - axis_point
            radial[:, 0] = 0.0
            side = np.abs(n[:, 0]) < 0.5  # the curved face, not the end caps
            r = np.linalg.norm(radial[side], axis=1)
            if side.any():
                np.testing.assert_allclose(r, 0.5, atol=2e-3)
                cos = np.einsum("ij,ij->i", radial[side] / r[:, None], n[side])
                self.assertGreater(cos.min(), 0.99)


class CameraFromView(unittest.TestCase):
    def test_a_perspective_view_from_above(self):
        # Coin's default orientation looks down its -Z: from above in FreeCAD, Y up on screen.
        c = camera.camera_from_view((1000, 2000, 10000), App.Rotation(), 10000, height_angle=math.radians(45))
        np.testing.assert_allclose(c.position, (1.0, 10.0, -2.0), atol=1e-9)
        np.testing.assert_allclose(c.target, (1.0, 0.0, -2.0), atol=1e-9)
        np.testing.assert_allclose(c.up, (0.0, 0.0, -1.0), atol=1e-9)  # FreeCAD's +Y is libibl's -Z
        self.assertAlmostEqual(c.vertical_fov_degrees, 45.0)

    def test_a_front_view_looking_along_plus_y(self):
        # FreeCAD's front view: the camera on -Y looking at +Y with Z up.
        turn = App.Rotation(App.Vector(1, 0, 0), 90)
        c = camera.camera_from_view((0, -5000, 0), turn, 5000, height_angle=math.radians(30))
        np.testing.assert_allclose(c.position, (0.0, 0.0, 5.0), atol=1e-9)
        np.testing.assert_allclose(c.target, (0.0, 0.0, 0.0), atol=1e-9)
        np.testing.assert_allclose(c.up, (0.0, 1.0, 0.0), atol=1e-9)

    def test_an_orthographic_view_is_orthographic_and_as_tall(self):
        c = camera.camera_from_view((0, 0, 10000), App.Rotation(), 10000, orthographic_height=4000)
        np.testing.assert_allclose(c.target, (0.0, 0.0, 0.0), atol=1e-9)
        self.assertAlmostEqual(c.orthographic_height, 4.0, places=9)
        # Looking down FreeCAD's -Z is looking down libibl's -Y, from far enough for any clip planes.
        direction = np.subtract(c.target, c.position)
        np.testing.assert_allclose(direction / np.linalg.norm(direction), (0, -1, 0), atol=1e-9)
        self.assertGreater(np.linalg.norm(direction), 100.0)


class RenderADocument(DocumentTest):
    def test_the_box_casts_its_shadow_away_from_the_light(self):
        add_box(self.doc, "Slab", (10000, 10000, 200), at=(-5000, -5000, -200))
        add_box(self.doc, "Box", (2000, 2000, 2000), at=(-1000, -1000, 0))
        self.doc.recompute()
        with tempfile.TemporaryDirectory() as folder:
            # A dim uniform sky and one bright texel 45 degrees up towards FreeCAD's +X (libibl's
            # +X, +Y): u = 0.5 + atan2(x, -z) / 2 pi = 0.75, v = acos(y) / pi = 0.25.
            sky = np.full((32, 64, 3), 0.05, np.float32)
            sky[8, 48] = 5000.0
            probe = os.path.join(folder, "one_light.exr")
            ibl.write_image(sky, probe, ibl.ImageEncoding.Linear)
            prefs = Preferences()
            prefs.probe, prefs.output = probe, folder
            view = camera.camera_from_view((0, 0, 20000), App.Rotation(), 20000,
                                           height_angle=2 * math.atan(6 / 20))
            result, rendered, image = render.render_document(self.doc, view, (160, 120), prefs=prefs)
            self.assertTrue(os.path.exists(image) and os.path.exists(image[:-4] + ".exr"))
        self.assertEqual(rendered.triangle_count(), 24)
        hdr = result.hdr.array
        # 0.1 m a pixel on the slab: x = -2 m (in the shadow) is column 60, x = +2 m column 100,
        # and y = +-2 m (beside the box, lit) rows 40 and 80.
        shadow, lit = hdr[60, 60].mean(), hdr[60, 100].mean()
        self.assertLess(shadow, 0.3 * lit)
        self.assertGreater(hdr[40, 60].mean(), 0.7 * lit)
        self.assertGreater(hdr[80, 60].mean(), 0.7 * lit)


class BadInput(DocumentTest):
    def test_an_unreadable_probe_is_an_error_naming_the_file(self):
        add_box(self.doc, "Box", (1000, 1000, 1000))
        self.doc.recompute()
        view = camera.camera_from_view((0, 0, 20000), App.Rotation(), 20000, height_angle=math.radians(20))
        with tempfile.TemporaryDirectory() as folder:
            broken = os.path.join(folder, "broken.exr")
            with open(broken, "wb") as f:
                f.write(b"not an image")
            prefs = Preferences()
            prefs.output, prefs.probe = folder, broken
            with self.assertRaisesRegex(ibl.Error, "broken.exr"):
                render.render_document(self.doc, view, (64, 48), prefs=prefs)
            prefs.probe = os.path.join(folder, "missing.hdr")
            with self.assertRaisesRegex(ibl.Error, "missing.hdr: no such file"):
                render.render_document(self.doc, view, (64, 48), prefs=prefs)


class LiveView(DocumentTest):
    def test_the_hand_over_is_the_scene_setup_and_camera_the_viewer_reads(self):
        from freecad_ibl import live_view

        add_box(self.doc, "Slab", (10000, 10000, 200), at=(-5000, -5000, -200))
        add_box(self.doc, "Box", (2000, 2000, 2000), at=(-1000, -1000, 0))
        self.doc.recompute()
        setup = light_setup.create(self.doc)
        setup.Lights, setup.Rotation = 16, 30.0
        view = camera.camera_from_view((0, 0, 20000), App.Rotation(), 20000, height_angle=math.radians(30))
        with tempfile.TemporaryDirectory() as folder:
            prefs = Preferences()
            prefs.output = folder
            job_path = live_view.hand_over(self.doc, view, (320, 200), prefs=prefs)
            job = ibl.load_render_job(job_path)
            handed = ibl.load_scene(job.model)
            built = scene.SceneBuilder().build(self.doc, prefs.tolerance_mm)
            self.assertEqual(handed.triangle_count(), built.triangle_count())
            np.testing.assert_allclose(handed.bounds().min, built.bounds().min, atol=1e-5)
            np.testing.assert_allclose(handed.bounds().max, built.bounds().max, atol=1e-5)
            self.assertEqual((job.lights.count, job.probe_options.rotation_degrees), (16, 30.0))
            self.assertEqual((job.render.width, job.render.height), (320, 200))
            np.testing.assert_allclose(job.view.position, view.position, atol=1e-9)
            self.assertIsNone(job.image)
            # No display here (freecadcmd, no Xvfb): the viewer says so and ends, and the log
            # keeps its words for the command's report.
            env_display = os.environ.pop("DISPLAY", None)
            try:
                code = live_view.launch(job_path, ["--frames", "1"]).wait(timeout=120)
            finally:
                if env_display is not None:
                    os.environ["DISPLAY"] = env_display
            with open(live_view.log_of(job_path)) as log:
                said = log.read()
            self.assertEqual(code, 2)
            self.assertIn("no display", said)


class CompositeIntoPhotograph(DocumentTest):
    def test_a_box_put_into_a_photograph_shades_the_floor_beside_it(self):
        import json

        from freecad_ibl import composite

        add_box(self.doc, "Box", (400, 400, 400), at=(-200, -200, 0))
        self.doc.recompute()
        view = ibl.Camera(position=(0, 1.6, 2.2), target=(0, 0.15, 0), vertical_fov_degrees=45)
        with tempfile.TemporaryDirectory() as folder:
            prefs = Preferences()
            prefs.output = folder
            # The "photograph": the empty floor as the compositor's own solve sees it under the
            # built-in sky, albedo 0.5, white where there is no floor.
            white = os.path.join(folder, "white.exr")
            ibl.write_image(np.ones((120, 160, 3), np.float32), white, ibl.ImageEncoding.Linear)
            with open(composite.make_job(self.doc, white, view, prefs=prefs)) as f:
                empty = json.load(f)
            empty["objects"] = []
            empty["floor"]["albedo"] = [0.5, 0.5, 0.5]
            empty_path = os.path.join(folder, "empty.json")
            with open(empty_path, "w") as f:
                json.dump(empty, f)
            floor = np.asarray(ibl.composite_job(empty_path)["layers"]["e2_without"])
            photo = os.path.join(folder, "photo.exr")
            ibl.write_image(np.where(floor > 0, floor / math.pi, 1.0).astype(np.float32), photo, ibl.ImageEncoding.Linear)
            photo_pixels = np.asarray(ibl.read_image(photo).image)

            job_path = composite.make_job(self.doc, photo, view, prefs=prefs)
            png, exr = composite.outputs(job_path)
            facts = ibl.composite_job(job_path, png=png, exr=exr)
            self.assertTrue(os.path.exists(png) and os.path.exists(exr))
        self.assertAlmostEqual(facts["floor_albedo"][1], 0.5, delta=0.05)  # estimated from the photograph
        mask = np.asarray(facts["layers"]["mask"])[..., 0]
        result = np.asarray(facts["layers"]["composite"])
        self.assertGreater((mask > 0.5).sum(), 200)  # the box covers its pixels
        # The floor around the box holds its shadow (the built-in sky's sun: the darkest tenth of
        # it at most 70% of the photograph); the floor far from it is as photographed.
        ratio = result[..., 1] / np.maximum(photo_pixels[..., 1], 1e-6)
        floor_only = (mask == 0) & (floor[..., 1] > 0)
        ys, xs = np.nonzero(mask > 0.5)
        around = np.zeros_like(floor_only)
        around[max(ys.min() - 25, 0):ys.max() + 25, max(xs.min() - 25, 0):xs.max() + 25] = True
        near, far = around & floor_only, ~around & floor_only
        self.assertGreater(near.sum(), 200)
        self.assertGreater(far.sum(), 200)
        self.assertLess(np.percentile(ratio[near], 10), 0.7)
        self.assertAlmostEqual(np.median(ratio[far]), 1.0, delta=0.03)


class ShapesThatGiveNothing(DocumentTest):
    def test_an_infinite_face_is_left_out_by_name_and_the_rest_renders(self):
        add_box(self.doc, "Box", (1000, 1000, 1000))
        plane = self.doc.addObject("Part::Feature", "Plane")
        plane.Shape = Part.Plane().toShape()  # unbounded: OpenCASCADE meshes it to nothing
        self.doc.recompute()
        builder = scene.SceneBuilder()
        built = builder.build(self.doc)
        self.assertEqual(built.triangle_count(), 12)
        self.assertEqual(builder.left_out, ["Plane"])
        self.doc.removeObject("Box")
        with self.assertRaisesRegex(ibl.Error, "IBLTest: the visible objects tessellate to no triangles"):
            builder.build(self.doc)


class LightSetupInTheDocument(DocumentTest):
    def test_the_setup_fills_the_job_and_is_saved_with_the_document(self):
        setup = light_setup.create(self.doc)
        setup.Rotation, setup.Intensity, setup.Lights, setup.ShadowedLights = 90, 2.5, 64, 8
        setup.Latitude, setup.Year, setup.Month, setup.Day, setup.HourUTC = 51.5, 2027, 3, 20, 9.5
        setup.LightMethod, setup.ToneOperator, setup.Exposure = "lloyd", "reinhard", -1.0
        job = light_setup.apply(setup, ibl.RenderJob())
        self.assertIsNone(job.probe)
        self.assertEqual((job.probe_options.rotation_degrees, job.probe_options.intensity), (90.0, 2.5))
        self.assertEqual((job.sky.latitude_degrees, job.sky.year, job.sky.month, job.sky.day, job.sky.hour_utc),
                         (51.5, 2027, 3, 20, 9.5))
        self.assertEqual((job.lights.method, job.lights.count, job.render.shadowed_lights),
                         (ibl.LightMethod.Lloyd, 64, 8))
        self.assertEqual((job.tone.op, job.tone.exposure), (ibl.ToneOperator.Reinhard, -1.0))
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "setup.FCStd")
            self.doc.saveAs(path)
            App.closeDocument(self.doc.Name)
            self.doc = App.openDocument(path)
            again = light_setup.find(self.doc)
            self.assertIsNotNone(again)
            self.assertIsInstance(again.Proxy, light_setup.LightSetup)
            self.assertEqual((float(again.Rotation), again.Intensity, again.LightMethod), (90.0, 2.5, "lloyd"))

    def test_a_new_setup_takes_the_arch_sites_place(self):
        import Arch

        site = Arch.makeSite()
        site.Latitude, site.Longitude = 48.85, 2.35
        setup = light_setup.create(self.doc)
        self.assertEqual((setup.Latitude, setup.Longitude), (48.85, 2.35))

    def test_render_view_uses_the_documents_setup(self):
        add_box(self.doc, "Slab", (10000, 10000, 200), at=(-5000, -5000, -200))
        self.doc.recompute()
        view = camera.camera_from_view((0, 0, 20000), App.Rotation(), 20000, height_angle=math.radians(20))
        setup = light_setup.create(self.doc)
        setup.Lights = 16
        with tempfile.TemporaryDirectory() as folder:
            prefs = Preferences()
            prefs.output = folder
            once = render.render_document(self.doc, view, (64, 48), prefs=prefs)[0]
            setup.Intensity = 2.0
            twice = render.render_document(self.doc, view, (64, 48), prefs=prefs)[0]
        self.assertEqual(len(once.lights), 16)
        # The sky's radiance doubled: so does every pixel of the linear picture.
        ratio = twice.hdr.array.mean() / once.hdr.array.mean()
        self.assertAlmostEqual(ratio, 2.0, delta=0.02)

    def test_the_preview_shows_the_sky_with_its_lights(self):
        job = ibl.RenderJob()
        job.lights.count = 16
        rgb = light_setup.preview(job, 128)
        self.assertEqual(rgb.shape, (64, 128, 3))
        self.assertGreater(rgb.max(), 0.5)

