"""The workbench in FreeCAD's GUI (ctest runs it under Xvfb with a throwaway HOME where the
workbench is linked into FreeCAD's Mod folder): it is listed and activates, its command is
active with a document open, Render view on a slab and a coloured box writes the picture and its
EXR and opens it in an image window, and FreeCAD's own 3D view draws the same pixels afterwards;
Live view hands the scene and setup to libibl's viewer, which draws the yellow box; Composite into
photograph puts the selected box into a photograph;
package.xml parses with App.Metadata and names the workbench's class. Exits through os._exit
with the status (FreeCAD exits 0 whatever a script does)."""

import os
import sys
import tempfile
import traceback

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def slot_exception(kind, value, trace):
    """An exception raised in a Qt slot (a timer, a button) reaches sys.excepthook, not our try."""
    traceback.print_exception(kind, value, trace, file=sys.stdout)
    failures.append(f"an exception in a Qt slot: {value}")


sys.excepthook = slot_exception


def close_dialogs():
    """A modal dialog (a command's error) would wait for a person: close it and fail."""
    from PySide import QtGui

    dialog = QtGui.QApplication.activeModalWidget()
    if dialog is not None:
        text = dialog.text() if hasattr(dialog, "text") else dialog.windowTitle()
        failures.append(f"a dialog: {text}")
        print(f"FAIL a dialog: {text}")
        dialog.close()

try:
    import FreeCAD as App
    import FreeCADGui as Gui
    from PySide import QtCore, QtGui

    watchdog = QtCore.QTimer()
    watchdog.timeout.connect(close_dialogs)
    watchdog.start(2000)

    metadata = App.Metadata(os.path.join(os.environ["IBL_FREECAD_PLUGIN"], "package.xml"))
    check([w.Classname for w in metadata.Content["workbench"]] == ["IBLWorkbench"], "package.xml names IBLWorkbench")
    check("IBLWorkbench" in Gui.listWorkbenches(), "the workbench is listed")
    Gui.activateWorkbench("IBLWorkbench")
    check(Gui.activeWorkbench().name() == "IBLWorkbench", "the workbench activates")

    doc = App.newDocument("GuiTest")
    slab = doc.addObject("Part::Box", "Slab")
    slab.Length, slab.Width, slab.Height = 10000, 10000, 200
    slab.Placement.Base = App.Vector(-5000, -5000, -200)
    box = doc.addObject("Part::Box", "Box")
    box.Length = box.Width = box.Height = 2000
    box.Placement.Base = App.Vector(-1000, -1000, 0)
    # An Arch wall with a window and a slab beside it, as a user draws them (the wall's baseline
    # hidden, as Arch does).
    import Arch
    import Draft

    line = Draft.makeWire([App.Vector(-5000, 8000, 0), App.Vector(5000, 8000, 0)])
    wall = Arch.makeWall(line, width=300, height=3000)
    window = Arch.makeWindowPreset("Open 1-pane", width=1200, height=1400, h1=100, h2=100, h3=100, w1=200,
                                   w2=100, o1=0, o2=100,
                                   placement=App.Placement(App.Vector(-600, 8000, 800), App.Rotation(App.Vector(1, 0, 0), 90)))
    window.Hosts = [wall]
    Arch.makeStructure(length=10000, width=3000, height=200).Placement.Base = App.Vector(0, 9700, -200)
    doc.recompute()
    box.ViewObject.ShapeColor = (1.0, 0.8, 0.0)
    view = Gui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    Gui.updateGui()
    check(Gui.Command.get("IBL_RenderView").isActive(), "Render view is active with a document open")

    # The light setup panel: a thumbnail of the sky and its lights that follows the rotation, and
    # on OK a setup object in the document.
    from freecad_ibl import light_setup
    from freecad_ibl.light_setup_panel import LightSetupPanel

    check(Gui.Command.get("IBL_LightSetup").isActive(), "Light setup is active with a document open")
    panel = LightSetupPanel(doc)
    first = panel.thumbnail.pixmap().toImage()
    check(not first.isNull() and first.width() == 256, "the panel shows the sky's thumbnail")
    panel.boxes["Rotation"].setValue(90.0)
    panel.boxes["Lights"].setValue(16)
    panel.update_thumbnail()
    check(panel.thumbnail.pixmap().toImage() != first, "the thumbnail follows the rotation")
    Gui.Control.showDialog(panel)
    panel.accept()
    setup = light_setup.find(doc)
    check(setup is not None and float(setup.Rotation) == 90.0 and setup.Lights == 16,
          "OK stores the setup in the document")

    # The preferences page shows the parameter store and writes it back.
    from freecad_ibl.preferences_page import PreferencesPage

    params = App.ParamGet("User parameter:BaseApp/Preferences/Mod/IBL")
    params.SetInt("Lights", 64)
    page = PreferencesPage()
    page.loadSettings()
    check(page.lights.value() == 64 and page.method.currentText() == "median-cut", "the preferences page loads")
    page.shadowed.setValue(16)
    page.tone.setCurrentText("reinhard")
    page.saveSettings()
    check(params.GetInt("ShadowedLights") == 16 and params.GetString("ToneOperator") == "reinhard",
          "the preferences page saves")

    folder = tempfile.mkdtemp()
    App.ParamGet("User parameter:BaseApp/Preferences/Mod/IBL").SetString("OutputFolder", folder)
    App.ParamGet("User parameter:BaseApp/Preferences/Mod/IBL").SetInt("Width", 320)
    App.ParamGet("User parameter:BaseApp/Preferences/Mod/IBL").SetInt("Height", 240)
    before = os.path.join(folder, "view_before.png")
    view.saveImage(before, 200, 150, "Current")
    mdi = Gui.getMainWindow().findChild(QtGui.QMdiArea)
    windows = len(mdi.subWindowList())
    Gui.runCommand("IBL_RenderView")
    Gui.updateGui()
    from freecad_ibl import render_view

    check(render_view.BUILDER.tessellated >= 5, f"the slab, the box and the Arch wall, window and slab were "
          f"tessellated ({render_view.BUILDER.tessellated} objects)")
    pictures = sorted(f for f in os.listdir(folder) if f.startswith("GuiTest-"))
    check(len(pictures) == 2 and pictures[0].endswith(".exr") and pictures[1].endswith(".png"),
          f"Render view wrote the PNG and the EXR ({pictures})")
    check(len(mdi.subWindowList()) == windows + 1, "the picture opened in a window of its own")
    if len(pictures) == 2:
        image = QtGui.QImage(os.path.join(folder, pictures[1]))
        check((image.width(), image.height()) == (320, 240), "the picture has the preferences' size")
        colours = [QtGui.QColor(image.pixel(x, y)) for x in range(0, 320, 2) for y in range(0, 240, 2)]
        yellow = sum(c.red() > c.blue() + 40 and c.green() > c.blue() + 20 for c in colours) / len(colours)
        check(yellow > 0.005, f"the box is yellow in the picture ({yellow:.1%} of it)")
    after = os.path.join(folder, "view_after.png")
    view.saveImage(after, 200, 150, "Current")
    a, b = QtGui.QImage(before), QtGui.QImage(after)
    differing = sum(a.pixel(x, y) != b.pixel(x, y) for x in range(a.width()) for y in range(a.height()))
    check(a.size() == b.size() and differing == 0, f"FreeCAD's own view is unchanged ({differing} pixels differ)")

    # Live view: the command is there, and the viewer it starts runs on the handed-over scene
    # and setup (two frames and a screenshot here instead of a person orbiting).
    from freecad_ibl import camera, live_view

    check(Gui.Command.get("IBL_LiveView").isActive(), "Live view is active with a document open")
    job_path = live_view.hand_over(doc, camera.active_view_camera(view), (320, 240), render_view.BUILDER)
    shot = os.path.join(folder, "live.png")
    viewer = live_view.launch(job_path, ["--frames", "2", "--screenshot", shot])
    code = viewer.wait(timeout=300)
    with open(live_view.log_of(job_path)) as log:
        said = log.read()
    check(code == 0 and os.path.exists(shot), f"the live viewer ran on the hand-over (status {code}: {said[-300:]})")
    check("16 median-cut lights" in said, "the live viewer took the document's light setup (16 lights)")
    if os.path.exists(shot):
        image = QtGui.QImage(shot)
        colours = [QtGui.QColor(image.pixel(x, y)) for x in range(0, image.width(), 2) for y in range(0, image.height(), 2)]
        yellow = sum(c.red() > c.blue() + 40 and c.green() > c.blue() + 20 for c in colours) / len(colours)
        check(yellow > 0.005, f"the live view shows the yellow box ({yellow:.1%})")

    # Composite into photograph: the panel asks for the photograph; the box put into a grey one
    # from this view writes the picture and opens it.
    from freecad_ibl import composite_panel

    check(Gui.Command.get("IBL_Composite").isActive(), "Composite into photograph is active with a document open")
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(box)
    panel = composite_panel.CompositePanel(doc, view)
    check(panel.objects == [box], "the composite panel takes the selection")
    import numpy as np

    import ibl

    width, height = view.getSize()
    photograph = os.path.join(folder, "grey.exr")
    ibl.write_image(np.full((height, width, 3), 0.4, np.float32), photograph, ibl.ImageEncoding.Linear)
    panel.photograph.setText(photograph)
    check("orthographic" in (panel.problem() or ""), "an orthographic view is refused with a word on what to do")
    view.setCameraType("Perspective")
    Gui.updateGui()
    check(panel.problem() is None, "a perspective view with a photograph is accepted")
    windows = len(mdi.subWindowList())
    panel.accept()
    Gui.updateGui()
    composed = [f for f in os.listdir(os.path.join(folder, "composite")) if f.endswith("-composite.png")]
    check(len(composed) == 1, f"the composite was written ({composed})")
    check(len(mdi.subWindowList()) == windows + 1, "the composite opened in a window of its own")
    if composed:
        image = QtGui.QImage(os.path.join(folder, "composite", composed[0]))
        colours = [QtGui.QColor(image.pixel(x, y)) for x in range(0, image.width(), 2) for y in range(0, image.height(), 2)]
        yellow = sum(c.red() > c.blue() + 40 and c.green() > c.blue() + 20 for c in colours) / len(colours)
        check(yellow > 0.002, f"the yellow box is in the composite ({yellow:.1%})")
except BaseException:
    traceback.print_exc(file=sys.stdout)
    failures.append("an exception")
print("FAILED" if failures else "PASSED", len(failures))
sys.stdout.flush()
os._exit(1 if failures else 0)
