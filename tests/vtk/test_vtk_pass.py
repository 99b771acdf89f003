"""vtkIBLPass in VTK's own Python, under Xvfb: the closed forms of the renderer's shadow tests
(a sphere on a plane under a uniform probe, a sun and its shadow), libibl's headless renderer on
the same scene, VTK's own image-based lighting on it, picking, reuse while the camera moves,
VTK's frame untouched, many lights, releasing everything, and bad input. Pictures are written
under pytest's tmp_path; a person can look at them there."""

import ctypes
import gc
import math
import os
import pathlib
import re
import resource

import numpy as np
import pytest
import vtk
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

import ibl
from ibl_vtk import vtkIBLPass

ALBEDO = 0.5
SIZE = 160
FOV = 60.0
HEIGHT = 5.0 / math.tan(math.radians(FOV / 2))  # the camera above sees the ground to +-5 m


def grey(actor, albedo=ALBEDO):
    p = actor.GetProperty()
    p.SetColor(albedo, albedo, albedo)
    p.SetDiffuse(1.0)
    p.SetSpecular(0.0)
    p.SetAmbient(0.0)
    return actor


def actor_of(source):
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(source.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    return grey(actor)


def sphere_source():
    sphere = vtk.vtkSphereSource()
    sphere.SetCenter(0, 1, 0)
    sphere.SetRadius(1.0)
    sphere.SetThetaResolution(96)
    sphere.SetPhiResolution(48)
    return sphere


def ground_source(half=6.0):
    plane = vtk.vtkPlaneSource()  # normal +Y: (point1 - origin) x (point2 - origin)
    plane.SetOrigin(-half, 0, -half)
    plane.SetPoint1(-half, 0, half)
    plane.SetPoint2(half, 0, -half)
    return plane


def window(size=(SIZE, SIZE)):
    ren = vtk.vtkRenderer()
    ren.SetBackground(0.1, 0.2, 0.3)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*size)
    win.AddRenderer(ren)
    return win, ren


def sphere_scene():
    win, ren = window()
    sphere, ground = actor_of(sphere_source()), actor_of(ground_source())
    ren.AddActor(ground)
    ren.AddActor(sphere)
    camera = ren.GetActiveCamera()
    camera.SetPosition(0, HEIGHT, 0)
    camera.SetFocalPoint(0, 0, 0)
    camera.SetViewUp(0, 0, -1)  # image right is +X, image down is +Z
    camera.SetViewAngle(FOV)
    ren.ResetCameraClippingRange()
    return win, ren, sphere, ground


def capture(win) -> np.ndarray:
    """The window's picture as floats in [0, 1], row 0 at the top."""
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    w, h, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[::-1, :, :3]
    return pixels.astype(np.float64) / 255.0


def save(pixels, path):
    ibl.write_image(np.ascontiguousarray(pixels, dtype=np.float32), path, ibl.ImageEncoding.Encoded)


def srgb_decode(v):
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def radiance_of(picture):
    """The linear radiance a linear_pass picture shows (green channel)."""
    return srgb_decode(picture[..., 1]) / 2.0**EXPOSURE


def probe_image(radiance: np.ndarray):
    """A lat-long probe (row 0 at the top, DESIGN.md's orientation) as VTK image data."""
    h, w, _ = radiance.shape
    image = vtk.vtkImageData()
    image.SetDimensions(w, h, 1)
    flat = np.ascontiguousarray(radiance[::-1].reshape(-1, 3), dtype=np.float32)
    array = numpy_to_vtk(flat, deep=True)
    array.SetName("radiance")
    image.GetPointData().SetScalars(array)
    return image


EXPOSURE = -2.0  # stops: a sunlit ground (1.6) stays below the display's white


def linear_pass(probe):
    """The pass with a display that decodes exactly: sRGB of 2^EXPOSURE times the radiance."""
    p = vtkIBLPass()
    p.SetProbeImage(probe)
    p.SetToneOperatorToExposure()
    p.SetExposure(EXPOSURE)
    p.AutoExposureOff()
    p.BackgroundOff()
    return p


def ground_points():
    t = math.tan(math.radians(FOV / 2))
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    return ((x + 0.5) / SIZE * 2 - 1) * t * HEIGHT, ((y + 0.5) / SIZE * 2 - 1) * t * HEIGHT


def view_factor(d):
    """From a point of the plane at distance d from the contact to a unit sphere resting on it."""
    return 1.0 / (d * d + 1.0) ** 1.5


class Messages:
    """VTK's errors and warnings of an object, as the pass reports them."""

    def __init__(self, obj):
        self.errors, self.warnings = [], []
        obj.AddObserver("ErrorEvent", self._error)
        obj.AddObserver("WarningEvent", self._warning)

    @vtk.calldata_type(vtk.VTK_STRING)
    def _error(self, _obj, _event, text):
        self.errors.append(text)

    @vtk.calldata_type(vtk.VTK_STRING)
    def _warning(self, _obj, _event, text):
        self.warnings.append(text)


def test_the_pass_draws_in_an_opengl_4_3_core_context():
    win, ren, _, _ = sphere_scene()
    p = vtkIBLPass()
    messages = Messages(p)
    ren.SetPass(p)
    win.Render()
    description = p.GetGLDescription()
    version = description.split(", ")[-1]
    major, minor = (int(v) for v in version.split()[0].split(".")[:2])
    assert (major, minor) >= (4, 3) and "Core Profile" in version, description
    assert p.GetNumberOfLitActors() == 2 and p.GetSceneConversions() == 1
    assert not messages.errors, messages.errors
    assert "vtkIBLPass" in str(p) and "ProbeFileName" in str(p)  # PrintSelf


def test_sphere_on_a_plane_takes_its_view_factor_where_vtks_own_ibl_does_not(tmp_path):
    probe = probe_image(np.ones((64, 128, 3), np.float32))
    x, z = ground_points()
    d = np.hypot(x, z)
    expected = ALBEDO * (1 - view_factor(d))
    rings = [(1.25, 1.5), (1.5, 2.0), (2.0, 3.0), (3.0, 4.5)]

    win, ren, _, _ = sphere_scene()
    ren.SetPass(linear_pass(probe))
    win.Render()
    pixels = capture(win)
    save(pixels, tmp_path / "vtk_pass_uniform_sky.png")
    value = radiance_of(pixels)
    for lo, hi in rings:
        ring = (d > lo) & (d < hi)
        error = np.mean(value[ring] / expected[ring]) - 1
        print(f"pass {lo}-{hi} R: mean error {error:+.2%}")
        assert abs(error) < 0.04, (lo, hi)

    # VTK's own image-based lighting of the same probe has no shadows from it: the ground beside
    # the sphere is as bright as far from it. Its occlusion against the closed form's.
    win2, ren2, sphere2, ground2 = sphere_scene()
    for actor in (sphere2, ground2):
        actor.GetProperty().SetInterpolationToPBR()
        actor.GetProperty().SetMetallic(0.0)
        actor.GetProperty().SetRoughness(1.0)
    texture = vtk.vtkTexture()
    texture.SetInputData(probe)
    texture.MipmapOn()
    texture.InterpolateOn()
    ren2.UseImageBasedLightingOn()
    ren2.SetEnvironmentTexture(texture)
    ren2.AutomaticLightCreationOff()
    ren2.RemoveAllLights()
    win2.Render()
    theirs = capture(win2)
    save(theirs, tmp_path / "vtk_own_ibl_uniform_sky.png")
    far = (d > 4.5) & (d < 5.0)

    def occlusion_error(picture, ring):
        value = srgb_decode(picture[..., 1])
        occlusion = 1 - np.mean(value[ring]) / np.mean(value[far] / (1 - view_factor(d[far])))
        return abs(occlusion - np.mean(view_factor(d[ring])))

    near = (d > 1.25) & (d < 2.0)
    ours, vtks = occlusion_error(pixels, near), occlusion_error(theirs, near)
    print(f"occlusion error beside the sphere: the pass {ours:.3f}, VTK's IBL {vtks:.3f}")
    assert ours < 0.02
    assert vtks > 5 * ours


def test_a_suns_shadow_is_where_the_geometry_says_and_as_dark_as_the_skys_share(tmp_path):
    h, w = 128, 256
    sky = 1.0
    radiance = np.full((h, w, 3), sky, np.float32)
    to_sun = np.array([0.6, 0.75, 0.3])
    to_sun /= np.linalg.norm(to_sun)
    # The sun's pixel (DESIGN.md: u = 0.5 + atan2(x, -z) / 2 pi, v = acos(y) / pi), 2 x 2 of them.
    u = 0.5 + math.atan2(to_sun[0], -to_sun[2]) / (2 * math.pi)
    v = math.acos(to_sun[1]) / math.pi
    col, row = int(u * w), int(v * h)
    patch = (slice(row, row + 2), slice(col, col + 2))
    theta = (np.arange(row, row + 2) + 0.5) / h * math.pi
    solid_angle = np.sum(np.sin(theta)) * 2 * (2 * math.pi / w) * (math.pi / h)
    sun_irradiance = 3 * math.pi * sky  # normal to the sun
    radiance[patch] = sky + sun_irradiance / solid_angle
    win, ren, _, _ = sphere_scene()
    ren.SetPass(linear_pass(probe_image(radiance)))
    win.Render()
    pixels = capture(win)
    save(pixels, tmp_path / "vtk_pass_sun_and_sky.png")
    value = radiance_of(pixels)

    x, z = ground_points()
    d = np.hypot(x, z)
    p = np.stack([x, np.zeros_like(x), z], -1) - np.array([0, 1, 0])
    along = p @ to_sun
    miss = np.sqrt(np.maximum(np.sum(p * p, -1) - along**2, 0))
    beside = d > 1.25
    shadowed = (miss < 0.85) & (along < 0) & beside
    lit = ((miss > 1.15) | (along > 0)) & beside
    sky_part = ALBEDO * sky * (1 - view_factor(d))
    sun_part = ALBEDO / math.pi * sun_irradiance * to_sun[1]
    assert shadowed.sum() > 200 and lit.sum() > 5000
    shadow_error = np.mean(value[shadowed] / sky_part[shadowed]) - 1
    lit_error = np.mean(value[lit] / (sky_part + sun_part)[lit]) - 1
    print(f"sun shadow: {shadowed.sum()} pixels, mean error {shadow_error:+.2%}; lit: {lit.sum()}, {lit_error:+.2%}")
    assert abs(shadow_error) < 0.08
    assert abs(lit_error) < 0.05


def mesh_of(source) -> ibl.Mesh:
    """What the pass makes of a VTK source, made here through libibl's own Python."""
    triangles = vtk.vtkTriangleFilter()
    triangles.SetInputConnection(source.GetOutputPort())
    triangles.Update()
    data = triangles.GetOutput()
    mesh = ibl.Mesh()
    mesh.name = source.GetClassName()
    mesh.positions = vtk_to_numpy(data.GetPoints().GetData()).tolist()
    mesh.normals = vtk_to_numpy(data.GetPointData().GetNormals()).tolist()
    mesh.indices = vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3).tolist()
    return mesh


def test_the_pass_draws_what_libibls_headless_renderer_draws(tmp_path):
    rng = np.random.default_rng(7)
    radiance = (0.5 + rng.random((64, 128, 3))).astype(np.float32)
    radiance[10:13, 40:43] = 400.0
    win, ren, _, _ = sphere_scene()
    ren.SetPass(linear_pass(probe_image(radiance)))
    win.Render()
    theirs = capture(win)

    win.ReleaseCurrent()  # EGL's context and VTK's GLX one cannot both be current on a thread
    with ibl.HeadlessGLContext.create() as context:
        scene = ibl.Scene()
        material = ibl.Material()
        material.diffuse = (ALBEDO,) * 3
        material.specular = (0, 0, 0)
        scene.materials.append(material)
        scene.meshes.append(mesh_of(ground_source()))
        scene.meshes.append(mesh_of(sphere_source()))
        probe = ibl.Probe.from_array(radiance, "latlong")
        renderer = ibl.Renderer(ibl.RenderOptions(width=SIZE, height=SIZE))
        renderer.set_scene(scene)
        renderer.set_lights(ibl.place_lights(ibl.extract_lights(probe), scene.bounds()))
        near, far = ren.GetActiveCamera().GetClippingRange()
        camera = ibl.Camera(position=(0, HEIGHT, 0), target=(0, 0, 0), up=(0, 0, -1), vertical_fov_degrees=FOV,
                            near_plane=near, far_plane=far)
        ours = np.asarray(ibl.tonemap(renderer.render(camera), "exposure", exposure=EXPOSURE), dtype=np.float64)
        context.release()
    ours = np.round(np.clip(ours, 0, 1) * 255) / 255
    # VTK's window again after libibl's EGL context: the same picture, but for the shadow cache's
    # frames (the third on reuse the last frame's shadows: docs/renderer.md).
    win.Render()
    again = np.abs(capture(win) - theirs) * 255
    print(f"the pass again after EGL, 8-bit codes: mean {again.mean():.3f}, max {again.max():.0f}")
    assert again.mean() < 0.1 and again.max() <= 8
    save(theirs, tmp_path / "vtk_pass.png")
    save(ours, tmp_path / "headless.png")
    difference = np.abs(theirs - ours) * 255
    print(f"pass against headless, 8-bit codes: mean {difference.mean():.3f}, max {difference.max():.0f}")
    assert difference.mean() < 0.5
    assert np.percentile(difference, 99.9) <= 2


def display_of(ren, point):
    coordinate = vtk.vtkCoordinate()
    coordinate.SetCoordinateSystemToWorld()
    coordinate.SetValue(*point)
    return coordinate.GetComputedDisplayValue(ren)


def test_a_parallel_projection_draws_where_vtk_draws():
    # VTK's own frame and the pass's, both in parallel projection: the actors cover the same
    # pixels (the renderer's background shows around them in both).
    def covered(with_pass):
        win, ren, _, _ = sphere_scene()
        camera = ren.GetActiveCamera()
        camera.SetPosition(4, 5, 7)
        camera.ParallelProjectionOn()
        camera.SetParallelScale(4.0)
        ren.ResetCameraClippingRange()
        if with_pass:
            ren.SetPass(linear_pass(probe_image(np.ones((64, 128, 3), np.float32))))
        win.Render()
        picture = capture(win)
        return np.abs(picture - np.array([0.1, 0.2, 0.3])).max(axis=2) > 0.02

    theirs, ours = covered(False), covered(True)
    differ = (theirs != ours).mean()
    print(f"parallel projection: {differ:.2%} of the pixels covered differently")
    assert theirs.mean() > 0.3
    assert differ < 0.01


def test_pickers_hit_the_right_actor_with_the_pass():
    win, ren, sphere, ground = sphere_scene()
    ren.SetPass(vtkIBLPass())
    win.Render()
    top = display_of(ren, (0, 2, 0))
    side = display_of(ren, (4, 0, 4))
    prop_picker = vtk.vtkPropPicker()
    cell_picker = vtk.vtkCellPicker()
    for (x, y), actor in ((top, sphere), (side, ground)):
        assert prop_picker.Pick(x, y, 0, ren) and prop_picker.GetActor() is actor
        assert cell_picker.Pick(x, y, 0, ren) and cell_picker.GetActor() is actor
    selector = vtk.vtkHardwareSelector()
    selector.SetRenderer(ren)
    selector.SetFieldAssociation(vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS)
    selector.SetArea(top[0] - 1, top[1] - 1, top[0] + 1, top[1] + 1)
    selection = selector.Select()
    assert selection.GetNumberOfNodes() == 1
    prop = selection.GetNode(0).GetProperties().Get(vtk.vtkSelectionNode.PROP())
    assert prop is sphere


def test_camera_moves_keep_the_scene_and_shadow_maps_and_an_actor_move_converts_again():
    win, ren, sphere, _ = sphere_scene()
    p = vtkIBLPass()
    ren.SetPass(p)
    win.Render()
    assert p.GetSceneConversions() == 1 and p.GetFramesRendered() == 1
    maps = p.GetShadowMapUpdates()
    assert maps > 0
    win.Render()  # nothing changed (an expose): VTK draws the last frame again
    assert p.GetFramesRendered() == 1
    # A trackball drag, as the interactor gets it from the window system.
    interactor = vtk.vtkRenderWindowInteractor()
    interactor.SetRenderWindow(win)
    interactor.SetInteractorStyle(vtk.vtkInteractorStyleTrackballCamera())
    interactor.Initialize()
    before = ren.GetActiveCamera().GetPosition()
    interactor.SetEventInformation(SIZE // 2, SIZE // 2)
    interactor.LeftButtonPressEvent()
    for step in range(1, 4):
        interactor.SetEventInformation(SIZE // 2 + 12 * step, SIZE // 2 + 4 * step)
        interactor.MouseMoveEvent()
    interactor.LeftButtonReleaseEvent()
    assert ren.GetActiveCamera().GetPosition() != before  # the drag turned the camera
    assert p.GetSceneConversions() == 1 and p.GetFramesRendered() > 1
    assert p.GetShadowMapUpdates() == maps
    sphere.SetPosition(1.0, 0, 0)
    win.Render()
    assert p.GetSceneConversions() == 2
    assert p.GetShadowMapUpdates() > maps  # the sphere's shadows moved with it
    sphere.GetProperty().SetColor(0.9, 0.1, 0.1)
    win.Render()
    assert p.GetSceneConversions() == 3


def test_vtks_frame_without_the_pass_is_unchanged_after_frames_with_it():
    win, ren, _, _ = sphere_scene()
    text = vtk.vtkTextActor()
    text.SetInput("overlay")
    ren.AddActor2D(text)
    win.Render()
    before = capture(win)
    p = vtkIBLPass()
    ren.SetPass(p)
    for _ in range(2):
        win.Render()
    with_pass = capture(win)
    ren.SetPass(None)
    win.Render()
    after = capture(win)
    assert np.array_equal(before, after)
    assert not np.array_equal(before, with_pass)
    # The overlay is drawn over the lit frame too: its pixels differ from a frame without it.
    text.SetVisibility(False)
    ren.SetPass(p)
    win.Render()
    without_text = capture(win)
    corner = (slice(SIZE - 30, SIZE), slice(0, 60))  # the text actor sits at the bottom left
    assert np.abs(with_pass[corner] - without_text[corner]).max() > 0.2


def test_colours_mapped_from_scalars_are_the_surfaces_colours(tmp_path):
    # A sphere coloured by its height through VTK's default lookup table (red at the bottom, blue
    # at the top), under a uniform probe: the pass shows the mapped colours, as VTK does.
    win, ren = window()
    sphere = sphere_source()  # held: a connection does not keep its source alive in Python
    elevation = vtk.vtkElevationFilter()
    elevation.SetInputConnection(sphere.GetOutputPort())
    elevation.SetLowPoint(0, 0, 0)
    elevation.SetHighPoint(0, 2, 0)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(elevation.GetOutputPort())
    mapper.SetScalarRange(0, 1)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    grey(actor, 1.0)
    ren.AddActor(actor)
    camera = ren.GetActiveCamera()
    camera.SetPosition(0, 1, 6)
    camera.SetFocalPoint(0, 1, 0)
    camera.SetViewAngle(30)
    ren.ResetCameraClippingRange()
    p = linear_pass(probe_image(np.ones((64, 128, 3), np.float32)))
    messages = Messages(p)
    ren.SetPass(p)
    win.Render()
    picture = capture(win)
    save(picture, tmp_path / "vtk_pass_scalars.png")
    assert not any("scalars" in w or "colours" in w for w in messages.warnings), messages.warnings
    top, bottom = display_of(ren, (0, 1.8, 1)), display_of(ren, (0, 0.2, 1))
    row = lambda d: SIZE - 1 - int(d[1])  # display y runs up, rows down
    upper, lower = picture[row(top), int(top[0])], picture[row(bottom), int(bottom[0])]
    print(f"upper {upper}, lower {lower}")
    assert upper[2] > upper[0] + 0.1  # blue above
    assert lower[0] > lower[2] + 0.1  # red below


def test_frames_while_the_camera_moves_are_quick_and_the_last_is_whole():
    win, ren, _, _ = sphere_scene()
    p = linear_pass(probe_image(np.ones((64, 128, 3), np.float32)))
    ren.SetPass(p)

    def blocky(picture):
        """The share of 2x2 blocks whose four pixels are one: a frame of half the size, stretched."""
        a = picture[0::2, 0::2]
        same = (a == picture[1::2, 0::2]) & (a == picture[0::2, 1::2]) & (a == picture[1::2, 1::2])
        return same.all(axis=2).mean()

    win.SetDesiredUpdateRate(15.0)  # what an interactor sets while it moves the camera
    ren.GetActiveCamera().Azimuth(20)
    win.Render()
    moving = capture(win)
    win.SetDesiredUpdateRate(0.0001)  # and at the end of the interaction
    win.Render()
    still = capture(win)
    print(f"2x2 blocks of one colour: moving {blocky(moving):.0%}, still {blocky(still):.0%}")
    assert blocky(moving) > 0.99
    assert blocky(still) < 0.9
    assert np.abs(moving - still).mean() < 0.02  # the same picture, coarser
    p.SetInteractiveResolution(1.0)
    win.SetDesiredUpdateRate(15.0)
    ren.GetActiveCamera().Azimuth(20)
    win.Render()
    assert blocky(capture(win)) < 0.9


def test_a_thousand_lights_at_a_small_size_complete():
    win, ren, _, _ = sphere_scene()
    win.SetSize(96, 96)
    p = vtkIBLPass()
    p.SetNumberOfLights(1024)
    messages = Messages(p)
    ren.SetPass(p)
    win.Render()
    assert not messages.errors, messages.errors
    assert p.GetNumberOfLitActors() == 2
    picture = capture(win)
    assert picture.mean() > 0.05


def resident_megabytes():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def test_deleting_the_pass_and_the_window_releases_everything():
    gl = ctypes.CDLL("libGL.so.1")

    def one_window():
        win, ren, _, _ = sphere_scene()
        p = vtkIBLPass()
        messages = Messages(p)
        ren.SetPass(p)
        win.Render()
        assert not messages.errors
        win.MakeCurrent()
        assert gl.glGetError() == 0  # libibl left no GL error in VTK's context
        win.Finalize()
        del p, ren, win
        gc.collect()

    one_window()
    one_window()
    start = resident_megabytes()
    for _ in range(6):
        one_window()
    growth = resident_megabytes() - start
    print(f"peak resident memory grew {growth:.1f} MB over 6 windows")
    assert growth < 60


def test_bad_input_gives_vtk_errors_and_vtk_still_draws(tmp_path):
    win, ren, _, _ = sphere_scene()
    p = vtkIBLPass()
    messages = Messages(p)
    p.SetProbeFileName(str(tmp_path / "missing.hdr"))
    ren.SetPass(p)
    win.Render()
    assert any("missing.hdr" in e and "no such file" in e for e in messages.errors), messages.errors
    assert p.GetNumberOfLitActors() == 0
    assert capture(win).std() > 0.02  # VTK drew the actors itself: not a blank frame
    win.Render()  # the same probe again: no second error, no retry
    assert len(messages.errors) == 1

    # A probe whose size fits no layout.
    odd = tmp_path / "odd.exr"
    ibl.write_image(np.ones((50, 300, 3), np.float32), odd)
    p.SetProbeFileName(str(odd))
    win.Render()
    assert len(messages.errors) == 2 and "odd.exr" in messages.errors[-1], messages.errors

    # A probe image of one channel.
    flat = vtk.vtkImageData()
    flat.SetDimensions(8, 4, 1)
    flat.AllocateScalars(vtk.VTK_FLOAT, 1)
    p.SetProbeImage(flat)
    win.Render()
    assert "3 or 4 components" in messages.errors[-1]


def test_lines_wireframes_and_empty_renderers_are_left_to_vtk_with_a_word():
    win, ren = window()
    p = vtkIBLPass()
    messages = Messages(p)
    ren.SetPass(p)
    win.Render()
    assert any("no visible actor with faces" in e for e in messages.errors), messages.errors

    # Faces with lines among them, lines alone, a wireframe.
    mixed = vtk.vtkAppendPolyData()
    sphere = sphere_source()  # held: a connection does not keep its source alive in Python
    mixed.AddInputConnection(sphere.GetOutputPort())
    line = vtk.vtkLineSource()
    line.SetPoint1(-2, 0.5, 0)
    line.SetPoint2(2, 0.5, 0)
    mixed.AddInputConnection(line.GetOutputPort())
    ren.AddActor(actor_of(mixed))
    ren.AddActor(actor_of(line))
    wire = actor_of(ground_source())
    wire.GetProperty().SetRepresentationToWireframe()
    ren.AddActor(wire)
    # Triangle strips and polygons of many sides are triangulated.
    strips = vtk.vtkStripper()
    strip_source = sphere_source()
    strips.SetInputConnection(strip_source.GetOutputPort())
    strips.Update()
    assert strips.GetOutput().GetNumberOfStrips() > 0
    ren.AddActor(actor_of(strips))
    polygon = vtk.vtkRegularPolygonSource()
    polygon.SetNumberOfSides(12)
    polygon.SetCenter(3, 0.5, 0)
    ren.AddActor(actor_of(polygon))
    ren.ResetCamera()
    win.Render()
    assert p.GetNumberOfLitActors() == 3
    assert any("lines and vertices" in w for w in messages.warnings), messages.warnings
    assert any("wireframe" in w for w in messages.warnings), messages.warnings
    assert capture(win).std() > 0.02


def test_the_readmes_vtk_example_sets_the_pass_as_it_says():
    readme = pathlib.Path(os.environ["IBL_SOURCE_DIR"]) / "README.md"
    (example,) = [b for b in re.findall(r"^```python\n(.*?)^```", readme.read_text(), flags=re.S | re.M) if "ibl_vtk" in b]
    renderer = vtk.vtkRenderer()
    names = {"renderer": renderer}
    exec(compile(example, "README.md", "exec"), names)
    assert renderer.GetPass() is names["ibl_pass"]
    assert names["ibl_pass"].GetProbeFileName() == "courtyard.exr"
