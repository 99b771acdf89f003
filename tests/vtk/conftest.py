"""The VTK pass's suite shares the Python suite's data fixtures (real data: skipped when missing,
failed in CI). It runs in VTK's Python under Xvfb (tests/CMakeLists.txt)."""

import importlib.util
import pathlib

_spec = importlib.util.spec_from_file_location(
    "ibl_python_suite_fixtures", pathlib.Path(__file__).resolve().parents[1] / "python" / "conftest.py")
_fixtures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_fixtures)

data_dir = _fixtures.data_dir
data_file = _fixtures.data_file
blender_probe = _fixtures.blender_probe
require_file = _fixtures.require_file
