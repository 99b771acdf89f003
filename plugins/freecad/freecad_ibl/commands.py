"""Registers the workbench's commands with FreeCAD (imported when the workbench activates)."""

import FreeCADGui as Gui

from .composite_panel import CompositeCommand
from .light_setup_panel import LightSetupCommand
from .live_view import LiveViewCommand
from .render_view import RenderViewCommand

COMMANDS = ["IBL_LightSetup", "IBL_RenderView", "IBL_LiveView", "IBL_Composite"]

Gui.addCommand("IBL_LightSetup", LightSetupCommand())
Gui.addCommand("IBL_RenderView", RenderViewCommand())
Gui.addCommand("IBL_LiveView", LiveViewCommand())
Gui.addCommand("IBL_Composite", CompositeCommand())
