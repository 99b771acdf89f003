"""Fixtures for the Python suite: real data (skipped when missing, failed in CI), the command line.

The suite runs against the package in the build tree: PYTHONPATH=<build>/python, IBL_SOURCE_DIR
set to the checkout (tests/CMakeLists.txt does both).
"""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import ibl

BLENDER_PROBES = pathlib.Path("/usr/share/blender/datafiles/studiolights/world")


# The virtual server's screen is larger than any window here, so nothing is clipped or covered.
XVFB_RUN = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"]


def _missing(what: str) -> None:
    """Skips the test for want of `what`, or fails it in CI (CI=true installs everything the
    tests need, and must never pass by testing nothing)."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} missing in CI")
    pytest.skip(f"{what} missing")


def _require(path: pathlib.Path) -> pathlib.Path:
    """The path when it exists; otherwise the test is skipped, or failed in CI."""
    if not path.exists():
        _missing(f"test data {path}")
    return path


@pytest.fixture(scope="module")
def gl():
    """One headless context for a test module (llvmpipe here); the tests need one, so none fails."""
    context = ibl.HeadlessGLContext.create()
    yield context
    context.close()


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
def require_file():
    """require_file(path): the path, or the test skipped (failed in CI) when it does not exist."""
    return _require


@pytest.fixture
def require_programs():
    """require_programs("pfsin", ...): skips the test unless every program is on PATH (fails in CI)."""

    def require(*names):
        missing = [name for name in names if shutil.which(name) is None]
        if missing:
            _missing("programs " + ", ".join(missing))

    return require


def _cli_environment() -> dict:
    """The environment in which `python -m ibl` finds this package."""
    package_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    return {**os.environ, "PYTHONPATH": os.pathsep.join([package_root, os.environ.get("PYTHONPATH", "")])}


@pytest.fixture
def run_cli_on_display(require_programs):
    """run_cli_on_display("view", path, ...): `python -m ibl ARGS` under xvfb-run (its own X
    server, DISPLAY unset), the CompletedProcess."""
    require_programs("xvfb-run")
    env = _cli_environment()
    env.pop("DISPLAY", None)

    def run(*args, timeout=600):
        return subprocess.run([*XVFB_RUN, sys.executable, "-m", "ibl", *map(str, args)], capture_output=True,
                              text=True, env=env, timeout=timeout)

    return run


@pytest.fixture
def run_cli():
    """run_cli("info", path): runs `python -m ibl` with this interpreter, returns the CompletedProcess."""

    env = _cli_environment()

    def run(*args, cwd=None):
        return subprocess.run([sys.executable, "-m", "ibl", *map(str, args)], capture_output=True, text=True,
                              cwd=cwd, env=env, timeout=600)

    return run


@pytest.fixture(autouse=True)
def restore_thread_count():
    """Tests that change the thread count leave it at the default (all cores)."""
    yield
    ibl.set_thread_count(0)
