"""The Composite into photograph command and its task panel: asks for the HDR photograph (the one
thing the document cannot give), then composes the selected objects (or every visible one) into
it from the 3D view's camera, lit by the light setup (freecad_ibl/composite.py), with progress in
the status bar; the picture opens in an image window."""

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtGui

import ibl
from IBLPaths import ICONS

from . import camera, composite
from .preferences import Preferences
from .render_view import BUILDER, Progress, has_3d_view, in_background, report_error
from .widgets import HDR_IMAGES, browse_row


def compose(doc, view, photograph, objects):
    """Composes `objects` (None: every visible one) of `doc`, seen from `view`, into `photograph`;
    returns the PNG's path, or None after reporting what went wrong."""
    prefs = Preferences()
    progress = Progress("libibl: composing")
    try:
        progress.show(0.05, "tessellating and writing the composite job")
        job_path = composite.make_job(doc, photograph, camera.active_view_camera(view), objects, BUILDER, prefs)
        png, exr = composite.outputs(job_path)
        facts = in_background(
            lambda report: ibl.composite_job(job_path, png=png, exr=exr,
                                             progress=lambda stage, fraction: report(0.2 + 0.8 * fraction, stage)),
            progress.show)
    except Exception as e:  # ibl.Error names the file, the field or the object; anything else is ours
        progress.stop()
        report_error("Composite into photograph", str(e))
        return None
    progress.stop(f"libibl: saved {png}")
    albedo = ", ".join(f"{a:.2f}" for a in facts["floor_albedo"])
    App.Console.PrintMessage(f"libibl: composed into {photograph} (floor albedo {albedo}); saved {png} and {exr}, "
                             f"the job in {job_path}\n")
    import ImageGui

    ImageGui.open(png)
    return png


class CompositePanel:
    """FreeCAD task panel: `form`, accept, reject."""

    def __init__(self, doc, view):
        self.doc, self.view = doc, view
        self.objects = [o for o in Gui.Selection.getSelection() if o.Document is doc] or None
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Composite into photograph")
        layout = QtGui.QFormLayout(self.form)
        self.photograph = QtGui.QLineEdit()
        self.photograph.setPlaceholderText("an HDR photograph (.exr, .hdr) taken from this view")
        layout.addRow("Photograph", browse_row(self.photograph, lambda: QtGui.QFileDialog.getOpenFileName(
            self.form, "HDR photograph", "", HDR_IMAGES)[0]))
        which = f"the {len(self.objects)} selected" if self.objects else "every visible object"
        layout.addRow("Objects", QtGui.QLabel(which))
        notes = QtGui.QLabel("The camera is this 3D view's: align it with the photograph first. The light is the "
                             "document's light setup (its probe or sky); the floor lies under the objects and its "
                             "albedo is estimated from the photograph.")
        notes.setWordWrap(True)
        layout.addRow(notes)

    def problem(self):
        """What keeps the composite from starting, in words for the user; None when nothing."""
        if not self.photograph.text().strip():
            return "choose the photograph to compose into"
        if self.view.getCameraType() == "Orthographic":
            return ("the 3D view is orthographic, and a photograph is a perspective: switch the view to perspective "
                    "(View > Perspective view) and align it with the photograph")
        return None

    def accept(self):
        problem = self.problem()
        if problem:
            report_error("Composite into photograph", problem)
            return False
        Gui.Control.closeDialog()
        compose(self.doc, self.view, self.photograph.text().strip(), self.objects)
        return True

    def reject(self):
        Gui.Control.closeDialog()
        return True


class CompositeCommand:
    def GetResources(self):
        return {
            "Pixmap": f"{ICONS}/ibl_composite.svg",
            "MenuText": "Composite into photograph",
            "ToolTip": "Put the selected objects into an HDR photograph, with their shadows on its floor (libibl)",
        }

    def IsActive(self):
        return has_3d_view()

    def Activated(self):
        Gui.Control.showDialog(CompositePanel(App.ActiveDocument, Gui.ActiveDocument.ActiveView))
