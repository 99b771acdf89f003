"""Fixtures for the Python suite: real data (skipped when missing, failed in CI), the command line.

The suite runs against the package in the build tree: PYTHONPATH=<build>/python, IBL_SOURCE_DIR
set to the checkout (tests/CMakeLists.txt does both).
"""

import os
import pathlib
import subprocess
import sys

import pytest

import ibl

BLENDER_PROBES = pathlib.Path("/usr/share/blender/datafiles/studiolights/world")


def _require(path: pathlib.Path) -> pathlib.Path:
    """The path when it exists; otherwise skips the test, or fails it in CI (CI=true), which must
    never pass by testing nothing."""
    if path.exists():
        return path
    if os.environ.get("CI") == "true":
        pytest.fail(f"test data missing in CI: {path}")
    pytest.skip(f"test data missing: {path}")


@pytest.fixture(scope="session")
def data_dir() -> pathlib.Path:
    """$IBL_DATA_DIR, or ../shared/data beside the checkout ($IBL_SOURCE_DIR)."""
    if os.environ.get("IBL_DATA_DIR"):
        return _require(pathlib.Path(os.environ["IBL_DATA_DIR"]))
    source = os.environ.get("IBL_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
    return _require(pathlib.Path(source) / ".." / "shared" / "data")


@pytest.fixture
def data_file(data_dir):
    """data_file("probes/grace_cross.hdr"): a file under data_dir, same skip/fail rule."""
    return lambda relative: _require(data_dir / relative)


@pytest.fixture
def blender_probe():
    """blender_probe("sunset"): one of the eight CC0 lat-long probes of Debian's blender-data."""
    return lambda name: _require(BLENDER_PROBES / f"{name}.exr")


@pytest.fixture
def run_cli():
    """run_cli("info", path): runs `python -m ibl` with this interpreter, returns the CompletedProcess."""

    package_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([package_root, os.environ.get("PYTHONPATH", "")])}

    def run(*args, cwd=None):
        return subprocess.run([sys.executable, "-m", "ibl", *map(str, args)], capture_output=True, text=True,
                              cwd=cwd, env=env, timeout=600)

    return run


@pytest.fixture(autouse=True)
def restore_thread_count():
    """Tests that change the thread count leave it at the default (all cores)."""
    yield
    ibl.set_thread_count(0)
