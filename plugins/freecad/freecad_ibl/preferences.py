"""The workbench's settings in FreeCAD's parameter store
(User parameter:BaseApp/Preferences/Mod/IBL), with the render job's defaults where unset."""

import os

import FreeCAD as App

from .light_setup import DEFAULT_TONE, METHODS

PATH = "User parameter:BaseApp/Preferences/Mod/IBL"


def group():
    return App.ParamGet(PATH)


class Preferences:
    """What Render view uses. probe: a light probe file, empty for the built-in sky; width and
    height: 0 for the 3D view's size; lights: 0 for the method's default count; shadowed_lights:
    -1 for all; tone: a tone operator's name; output: the folder pictures are saved in;
    tolerance_mm: the tessellation's chord tolerance."""

    def __init__(self):
        g = group()
        self.probe = g.GetString("Probe", "")
        self.width = g.GetInt("Width", 0)
        self.height = g.GetInt("Height", 0)
        self.method = g.GetString("LightMethod", METHODS[0])
        self.lights = g.GetInt("Lights", 0)
        self.shadowed_lights = g.GetInt("ShadowedLights", -1)
        self.tone = g.GetString("ToneOperator", DEFAULT_TONE)
        self.output = g.GetString("OutputFolder", "") or os.path.join(App.getUserAppDataDir(), "IBL", "renders")
        self.tolerance_mm = g.GetFloat("TessellationTolerance", 0.0) or 0.5

    def save(self):
        g = group()
        g.SetString("Probe", self.probe)
        g.SetInt("Width", self.width)
        g.SetInt("Height", self.height)
        g.SetString("LightMethod", self.method)
        g.SetInt("Lights", self.lights)
        g.SetInt("ShadowedLights", self.shadowed_lights)
        g.SetString("ToneOperator", self.tone)
        g.SetString("OutputFolder", self.output)
        g.SetFloat("TessellationTolerance", self.tolerance_mm)
