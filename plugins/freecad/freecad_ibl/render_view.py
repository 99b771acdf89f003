"""The Render view command: the active 3D view's visible objects, from its camera, at its size
(or the preferences'), lit and tone mapped by libibl; progress in the status bar, the picture in
a FreeCAD image window, saved as PNG and linear EXR in the output folder.

The document is tessellated on FreeCAD's main thread (its objects are not to be read from
another); the render job runs on a thread of its own, which keeps the GUI responsive and gives
libibl's headless (EGL) context a thread where no other GL context is current (Qt's is current
on the main thread, and one thread cannot hold both)."""

import queue
import threading

import FreeCAD as App
import FreeCADGui as Gui

import ibl
from IBLPaths import ICONS

from . import camera, render, scene
from .preferences import Preferences

#: One builder for the session, so an unchanged object is not tessellated again.
BUILDER = scene.SceneBuilder()


def report_error(title, message):
    """In the report view and a dialog: FreeCAD's way to say a command failed."""
    App.Console.PrintError(f"{title}: {message}\n")
    from PySide import QtGui

    QtGui.QMessageBox.critical(Gui.getMainWindow(), title, message)


class Progress:
    """FreeCAD's progress bar and status line, from 0 to 1."""

    def __init__(self, title):
        self.indicator = App.Base.ProgressIndicator()
        self.indicator.start(title, 100)
        self.steps = 0

    def show(self, fraction, message):
        App.Console.PrintLog(f"libibl: {message}\n")
        Gui.getMainWindow().statusBar().showMessage(f"libibl: {message}")
        while self.steps < min(int(fraction * 100), 100):
            self.indicator.next()
            self.steps += 1
        Gui.updateGui()

    def stop(self, message=""):
        self.indicator.stop()
        bar = Gui.getMainWindow().statusBar()
        bar.showMessage(message, 10000) if message else bar.clearMessage()


def in_background(work, progress):
    """Runs `work(report)` on a thread of its own while the GUI goes on, showing what it reports
    (`report(fraction, message)`) through `progress`; returns its result or raises what it raised."""
    steps, outcome = queue.Queue(), {}

    def run():
        try:
            outcome["result"] = work(lambda fraction, message: steps.put((fraction, message)))
        except BaseException as e:  # handed to the main thread, which reports it
            outcome["error"] = e

    worker = threading.Thread(target=run, name="libibl", daemon=True)
    worker.start()
    while worker.is_alive() or not steps.empty():
        try:
            progress(*steps.get(timeout=0.03))
        except queue.Empty:
            Gui.updateGui()
    if "error" in outcome:
        raise outcome["error"]
    return outcome["result"]


def run_in_background(job, the_scene, progress):
    """The render job in_background, its stages from 30% to 100% of the progress bar."""

    def work(report):
        return ibl.run_render_job(job, lambda step: None if step.done else report(0.3 + 0.7 * step.fraction, step.stage),
                                  scene=the_scene)

    return in_background(work, progress)


def has_3d_view():
    """The workbench's commands need an open document shown in a 3D view."""
    return Gui.ActiveDocument is not None and hasattr(Gui.ActiveDocument.ActiveView, "getCameraNode")


def picture_size(prefs, view):
    """The preferences' width and height, or the view's where they say 0."""
    width, height = view.getSize()
    return prefs.width or width, prefs.height or height


class RenderViewCommand:
    def GetResources(self):
        return {
            "Pixmap": f"{ICONS}/ibl_render_view.svg",
            "MenuText": "Render view",
            "ToolTip": "Render the active 3D view lit from a light probe (or the built-in sky) with libibl",
        }

    def IsActive(self):
        return has_3d_view()

    def Activated(self):
        prefs = Preferences()
        doc, view = App.ActiveDocument, Gui.ActiveDocument.ActiveView
        size = picture_size(prefs, view)
        progress = Progress("libibl: rendering")
        try:
            job, the_scene = render.prepare(
                doc, camera.active_view_camera(view), size, BUILDER, prefs,
                progress=lambda done, total, name: progress.show(0.3 * done / total, f"tessellating {name}"))
            result = run_in_background(job, the_scene, progress.show)
        except Exception as e:  # ibl.Error names the file or the object; anything else is ours
            progress.stop()
            report_error("Render view", str(e))
            return
        image = str(job.image)
        progress.stop(f"libibl: saved {image}")
        App.Console.PrintMessage(
            f"libibl: {the_scene.triangle_count()} triangles ({BUILDER.tessellated} objects tessellated), "
            f"{result.report.light_groups} light groups, rendered in {result.render_seconds:.2f} s, "
            f"{result.total_seconds:.2f} s in all; saved {image} and {job.hdr}\n")
        import ImageGui

        ImageGui.open(image)
