"""The Light setup command and its task panel: edits the document's light setup (creating it on
OK), with a thumbnail of the probe or sky and its lights that follows the rotation, the date and
the method as they change."""

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

import ibl
from IBLPaths import ICONS

from . import light_setup
from .widgets import HDR_IMAGES, browse_row


def qimage(rgb):
    """An RGB array in [0, 1] (row 0 at the top) as a QImage."""
    import numpy as np

    data = np.ascontiguousarray((np.clip(rgb, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8))
    h, w = data.shape[:2]
    return QtGui.QImage(data.tobytes(), w, h, 3 * w, QtGui.QImage.Format_RGB888).copy()


class LightSetupPanel:
    """FreeCAD task panel: `form`, accept, reject."""

    FIELDS = ("Rotation", "Intensity", "Latitude", "Longitude", "Year", "Month", "Day", "HourUTC", "Lights",
              "ShadowedLights", "Exposure")
    LABELS = {"Rotation": "Rotation (°)", "Latitude": "Latitude (° N)", "Longitude": "Longitude (° E)",
              "HourUTC": "Time (h, UTC)", "ShadowedLights": "Shadowed light groups", "Exposure": "Exposure (stops)"}
    SPECIAL = {"Lights": "the method's default", "ShadowedLights": "all"}  # at the lowest value

    def __init__(self, doc):
        self.doc = doc
        setup = light_setup.find(doc)
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Light setup")
        layout = QtGui.QFormLayout(self.form)
        self.thumbnail = QtGui.QLabel()
        self.thumbnail.setMinimumSize(256, 128)
        layout.addRow(self.thumbnail)
        self.probe = QtGui.QLineEdit()
        self.probe.setPlaceholderText("empty: the built-in sky")
        layout.addRow("Light probe", browse_row(self.probe, self.choose_probe))
        self.flip = QtGui.QCheckBox("stored upside down")
        layout.addRow("", self.flip)
        self.boxes = {}
        ranges = {"Rotation": (-360, 360, 1), "Intensity": (0.001, 1000, 0.1), "Latitude": (-90, 90, 0.1),
                  "Longitude": (-180, 180, 0.1), "Year": (1900, 2200, 1), "Month": (1, 12, 1), "Day": (1, 31, 1),
                  "HourUTC": (0, 24, 0.25), "Lights": (0, 4096, 1), "ShadowedLights": (-1, 256, 1),
                  "Exposure": (-20, 20, 0.5)}
        for name in self.FIELDS:
            low, high, step = ranges[name]
            box = QtGui.QSpinBox() if name in ("Year", "Month", "Day", "Lights", "ShadowedLights") else QtGui.QDoubleSpinBox()
            box.setRange(low, high)
            box.setSingleStep(step)
            if name in self.SPECIAL:
                box.setSpecialValueText(self.SPECIAL[name])
            self.boxes[name] = box
            layout.addRow(self.LABELS.get(name, name), box)
        self.method = QtGui.QComboBox()
        self.method.addItems(light_setup.METHODS)
        layout.addRow("Light method", self.method)
        self.tone = QtGui.QComboBox()
        self.tone.addItems(light_setup.TONE_OPERATORS)
        layout.addRow("Tone operator", self.tone)
        self.load(setup)
        # The thumbnail follows the settings, a moment after the last change.
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.setInterval(300)
        self.timer.timeout.connect(self.update_thumbnail)
        for box in self.boxes.values():
            box.valueChanged.connect(self.timer.start)
        self.probe.editingFinished.connect(self.timer.start)
        self.method.currentIndexChanged.connect(self.timer.start)
        self.flip.toggled.connect(self.timer.start)
        self.update_thumbnail()

    def load(self, setup):
        values = setup if setup is not None else light_setup.defaults(self.doc)
        self.probe.setText(values.Probe)
        self.flip.setChecked(values.FlipVertical)
        for name, box in self.boxes.items():
            box.setValue(float(getattr(values, name)) if isinstance(box, QtGui.QDoubleSpinBox) else int(getattr(values, name)))
        self.method.setCurrentText(values.LightMethod)
        self.tone.setCurrentText(values.ToneOperator)

    def store(self, target):
        target.Probe = self.probe.text().strip()
        target.FlipVertical = self.flip.isChecked()
        for name, box in self.boxes.items():
            setattr(target, name, box.value())
        target.LightMethod = self.method.currentText()
        target.ToneOperator = self.tone.currentText()

    def job(self):
        values = light_setup.defaults(self.doc)
        self.store(values)
        return light_setup.apply(values, ibl.RenderJob())

    def choose_probe(self):
        """A probe file from a dialog (browse_row puts it in the field); the thumbnail follows."""
        path = QtGui.QFileDialog.getOpenFileName(self.form, "Light probe", "", HDR_IMAGES)[0]
        if path:
            self.timer.start()
        return path

    def update_thumbnail(self):
        try:
            image = qimage(light_setup.preview(self.job(), 256))
            self.thumbnail.setPixmap(QtGui.QPixmap.fromImage(image))
            self.thumbnail.setToolTip("")
        except Exception as e:  # an unreadable probe: said in the panel, not a crash
            self.thumbnail.setText(str(e))
            self.thumbnail.setToolTip(str(e))

    def accept(self):
        self.timer.stop()  # the panel's widgets go with the dialog
        setup = light_setup.find(self.doc) or light_setup.create(self.doc)
        self.store(setup)
        self.doc.recompute()
        Gui.Control.closeDialog()
        return True

    def reject(self):
        self.timer.stop()
        Gui.Control.closeDialog()
        return True


class LightSetupCommand:
    def GetResources(self):
        return {
            "Pixmap": f"{ICONS}/ibl_light_setup.svg",
            "MenuText": "Light setup",
            "ToolTip": "Choose the light probe or the sky, the lights and the tone mapping; saved with the document",
        }

    def IsActive(self):
        return App.ActiveDocument is not None and Gui.Control.activeDialog() is False

    def Activated(self):
        Gui.Control.showDialog(LightSetupPanel(App.ActiveDocument))
