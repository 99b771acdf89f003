"""Registers the workbench's commands with FreeCAD (imported when the workbench activates)."""

import FreeCADGui as Gui

from .render_view import RenderViewCommand

COMMANDS = ["IBL_RenderView"]

Gui.addCommand("IBL_RenderView", RenderViewCommand())
