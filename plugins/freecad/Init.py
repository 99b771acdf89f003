"""libibl's workbench, without the GUI: registers its tests for `freecadcmd -t TestIBL`."""

import FreeCAD as App

App.__unit_test__ += ["TestIBL"]
