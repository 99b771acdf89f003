"""The README's Python example runs as printed, on the files it names (grace_cross.hdr, a 3DS
model) in a scratch folder, and writes what it says it writes."""

import os
import pathlib
import re

import ibl

README = pathlib.Path(os.environ.get("IBL_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])) / "README.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_the_python_example_runs_as_printed(tmp_path, data_file, monkeypatch):
    blocks = python_blocks(README.read_text())
    # The first is the library's example; the VTK one (tests/vtk) needs a renderer of VTK's.
    assert len(blocks) == 2 and "ibl_vtk" in blocks[1]
    (tmp_path / "grace_cross.hdr").symlink_to(data_file("probes/grace_cross.hdr"))
    (tmp_path / "model.3ds").symlink_to(data_file("models/sibenik/sibenik.3ds"))
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "README.md", "exec"), {})
    assert len(ibl.LightSet.load("lights.json").lights) == 64
    preview, render = ibl.read_image("lights.png").image, ibl.read_image("render.png").image
    assert (render.width, render.height) == (1280, 720)
    assert preview.width > 0
