"""The workbench's page in FreeCAD's preferences (Edit > Preferences > IBL): the settings of
preferences.py, with a file chooser for the probe and the output folder."""

from PySide import QtGui

import ibl

from .light_setup import METHODS, TONE_OPERATORS
from .preferences import Preferences
from .widgets import HDR_IMAGES, browse_row


class PreferencesPage:
    """FreeCAD's Python preference page: `form`, loadSettings and saveSettings."""

    def __init__(self):
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("IBL")
        form = QtGui.QFormLayout(self.form)
        self.probe = QtGui.QLineEdit()
        self.probe.setPlaceholderText("empty: the built-in sky")
        form.addRow("Light probe", browse_row(self.probe, lambda: QtGui.QFileDialog.getOpenFileName(
            self.form, "Light probe", "", HDR_IMAGES)[0]))
        self.width, self.height = QtGui.QSpinBox(), QtGui.QSpinBox()
        for box in (self.width, self.height):
            box.setRange(0, ibl.max_render_size)
            box.setSpecialValueText("the view's")
        form.addRow("Width (px)", self.width)
        form.addRow("Height (px)", self.height)
        self.method = QtGui.QComboBox()
        self.method.addItems(METHODS)
        form.addRow("Light method", self.method)
        self.lights = QtGui.QSpinBox()
        self.lights.setRange(0, 4096)
        self.lights.setSpecialValueText("the method's default")
        form.addRow("Lights", self.lights)
        self.shadowed = QtGui.QSpinBox()
        self.shadowed.setRange(-1, 256)
        self.shadowed.setSpecialValueText("all")
        form.addRow("Shadowed light groups", self.shadowed)
        self.tone = QtGui.QComboBox()
        self.tone.addItems(TONE_OPERATORS)
        form.addRow("Tone operator", self.tone)
        self.output = QtGui.QLineEdit()
        form.addRow("Output folder", browse_row(self.output, lambda: QtGui.QFileDialog.getExistingDirectory(
            self.form, "Output folder")))
        self.tolerance = QtGui.QDoubleSpinBox()
        self.tolerance.setRange(0.01, 1000.0)
        self.tolerance.setSuffix(" mm")
        form.addRow("Tessellation tolerance", self.tolerance)

    def loadSettings(self):
        p = Preferences()
        self.probe.setText(p.probe)
        self.width.setValue(p.width)
        self.height.setValue(p.height)
        self.method.setCurrentText(p.method)
        self.lights.setValue(p.lights)
        self.shadowed.setValue(p.shadowed_lights)
        self.tone.setCurrentText(p.tone)
        self.output.setText(p.output)
        self.tolerance.setValue(p.tolerance_mm)

    def saveSettings(self):
        p = Preferences()
        p.probe = self.probe.text().strip()
        p.width, p.height = self.width.value(), self.height.value()
        p.method = self.method.currentText()
        p.lights = self.lights.value()
        p.shadowed_lights = self.shadowed.value()
        p.tone = self.tone.currentText()
        p.output = self.output.text().strip() or p.output
        p.tolerance_mm = self.tolerance.value()
        p.save()
