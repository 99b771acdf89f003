"""Runs the FreeCAD workbench's tests (plugins/freecad/TestIBL.py) in FreeCAD's headless
interpreter, as `freecadcmd -t TestIBL` does once the workbench is installed, and exits with
their status: freecadcmd itself exits 0 whatever a script does or raises, so every way out is
os._exit. ctest runs it as `freecadcmd run_workbench_tests.py` with IBL_FREECAD_PLUGIN naming
the workbench's folder and PYTHONPATH the built ibl module."""

import os
import sys
import traceback
import unittest

try:
    sys.path.insert(0, os.environ["IBL_FREECAD_PLUGIN"])
    import TestIBL

    tests = unittest.defaultTestLoader.loadTestsFromModule(TestIBL)
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(tests)
    status = 0 if result.wasSuccessful() and result.testsRun > 0 else 1
except BaseException:
    traceback.print_exc(file=sys.stdout)
    status = 1
sys.stdout.flush()
os._exit(status)
