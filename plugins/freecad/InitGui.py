"""libibl's workbench: light the model in the 3D view from a real light probe, in one click.
Nothing heavy is imported until the workbench is activated."""

import os

import FreeCADGui as Gui


class IBLWorkbench(Gui.Workbench):
    MenuText = "IBL"
    ToolTip = "Light the model from an HDR light probe and render it in seconds (libibl)"

    def __init__(self):
        import IBLPaths

        self.__class__.Icon = os.path.join(IBLPaths.ICONS, "ibl_workbench.svg")

    def Initialize(self):
        from freecad_ibl import commands
        from freecad_ibl.preferences_page import PreferencesPage

        self.appendToolbar("IBL", commands.COMMANDS)
        self.appendMenu("&IBL", commands.COMMANDS)
        Gui.addPreferencePage(PreferencesPage, "IBL")

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(IBLWorkbench())
