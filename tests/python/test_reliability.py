"""What a hostile or careless user met (issue 15), each as it must be now: an error that names the
file or field, never a crash, a traceback or an input written over, and work that stays linear."""

import hashlib
import json
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import ibl
from test_composite import small_job

BAD_INDEX_VRML = """#VRML V2.0 utf8
Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ 0 0 0, 1 0 0, 0 1 0 ] }} coordIndex [ 0 1 {} -1 ] }} }}
"""


def digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def refused(result, *words):
    """The command failed as the command line fails: status 2, one `ibl: error:` line with `words`."""
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert "Traceback" not in result.stderr, result.stderr
    error = result.stderr.strip().splitlines()[-1]
    assert error.startswith("ibl: error: "), result.stderr
    for word in words:
        assert word in error, error
    return error


@pytest.mark.parametrize("index", [77, 3, -5])
def test_a_vrml_face_naming_a_missing_point_is_an_error_not_a_crash(tmp_path, run_cli, index):
    model = tmp_path / "bad.wrl"
    model.write_text(BAD_INDEX_VRML.format(index))
    refused(run_cli("render", model, "--out", tmp_path / "a.png", "--size", "16x16"),
            "bad.wrl: shape 1: face 0 names point", f"point {index}, but there are 3 points")
    with pytest.raises(ibl.Error, match="names point"):
        ibl.load_scene(model)
    job = small_job(tmp_path)
    spec = json.loads(job.read_text())
    spec["objects"] = [{"model": "bad.wrl"}]
    job.write_text(json.dumps(spec))
    refused(run_cli("composite", job, "--out", tmp_path / "c.png"), "job.json: objects[0].model", "names point")


def test_vrml_that_is_not_vrml_or_is_cut_short_says_so(tmp_path):
    (tmp_path / "garbage.wrl").write_text("solid nonsense\n")
    with pytest.raises(ibl.Error, match="not a VRML 2.0 file"):
        ibl.load_scene(tmp_path / "garbage.wrl")
    whole = "#VRML V2.0 utf8\nShape {\n geometry IndexedFaceSet {\n  coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }\n" \
            "  coordIndex [ 0 1 2 -1 ]\n }\n}\n"
    (tmp_path / "cut.wrl").write_text(whole[:whole.index("coordIndex")])
    with pytest.raises(ibl.Error, match="truncated: the '{' opened at line 3 is never closed"):
        ibl.load_scene(tmp_path / "cut.wrl")
    (tmp_path / "whole.wrl").write_text(whole)
    assert ibl.load_scene(tmp_path / "whole.wrl").triangle_count() == 1


REGRESSIONS = pathlib.Path(__file__).resolve().parents[2] / "fuzz" / "regressions"


MODEL_FORMATS = {".obj", ".3ds", ".gltf", ".glb", ".ply", ".stl", ".wrl"}


@pytest.mark.parametrize("model", sorted(p for p in REGRESSIONS.iterdir() if p.suffix in MODEL_FORMATS),
                         ids=lambda p: p.name)
def test_what_fuzzing_found_in_the_importers_is_an_error(tmp_path, run_cli, model):
    # fuzz_scene's finds (their names say what they did): Assimp and VTK's VRML parser crashed on
    # these, or read them for minutes.
    refused(run_cli("render", model, "--out", tmp_path / "a.png", "--size", "16x16"), model.name)


@pytest.mark.parametrize("image", sorted(p for p in REGRESSIONS.iterdir() if p.suffix not in MODEL_FORMATS),
                         ids=lambda p: p.name)
def test_what_fuzzing_found_in_the_image_readers_is_an_error_without_gigabytes(run_cli, image):
    # fuzz_probe's finds: 2 kB named .jpg with an Apple QuickTake signature, which OpenImageIO's
    # ImageInput::open handed on to LibRaw when the JPEG decoder refused it; LibRaw filled 5 GB
    # and took 7 s before it failed. 40 bytes of PFM header claiming 888x488248 pixels, for which
    # the image was filled with 5 GB of zeros before the decoder found the file ends; a PFM of
    # 8888888x24 pixels, for which OpenImageIO's own buffer threw std::bad_alloc through libibl
    # (a traceback from the command line, the end of a C++ caller). A fresh interpreter's peak resident memory (VmHWM: its own
    # since exec, where getrusage's maxrss carries the parent's from before the fork) says what
    # reading it cost.
    measured = subprocess.run(
        [sys.executable, "-c", "import re, sys, ibl\n"
         "try:\n    ibl.Probe.load(sys.argv[1])\nexcept ibl.Error as e:\n    print(e)\n"
         "print(re.search(r'VmHWM:\\s*(\\d+) kB', open('/proc/self/status').read())[1])", image],
        capture_output=True, text=True, timeout=120)
    assert measured.returncode == 0, measured.stderr
    message, peak_kib = measured.stdout.strip().splitlines()
    assert re.match(f"{re.escape(str(image))}: cannot (read|decode) image", message), message
    assert int(peak_kib) < 512 * 1024, f"reading {image.name} peaked at {int(peak_kib) // 1024} MiB"
    refused(run_cli("info", image), image.name, "image")


def test_a_ply_header_without_its_end_or_with_absurd_counts_is_refused_at_once(tmp_path):
    # The fuzzed file that hung Assimp also names "vertex" twice, which is now found first.
    with pytest.raises(ibl.Error, match='line 9: a second element "vertex"'):
        ibl.load_scene(REGRESSIONS / "assimp_ply_no_end_header_hang.ply")
    (tmp_path / "endless.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n" + "0\n" * 3)
    with pytest.raises(ibl.Error, match="endless.ply: not a valid PLY header: the file ends before end_header"):
        ibl.load_scene(tmp_path / "endless.ply")
    (tmp_path / "huge.ply").write_text("ply\nformat ascii 1.0\nelement vertex 4000000000\nend_header\n")
    with pytest.raises(ibl.Error, match="line 3: element vertex claims 4000000000 items"):
        ibl.load_scene(tmp_path / "huge.ply")


def test_a_ply_header_naming_an_element_or_its_format_twice_is_refused(tmp_path):
    # Assimp 5.2 writes past a buffer on a second "vertex" element (valgrind: 12 bytes past 36),
    # which the child trial cannot see without a checked allocator.
    with pytest.raises(ibl.Error, match='line 4: a second "format" line'):
        ibl.load_scene(REGRESSIONS / "assimp_ply_second_vertex_element_heap_overflow.ply")
    xyz = "property float x\nproperty float y\nproperty float z\n"
    (tmp_path / "two.ply").write_text("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "element vertex 3\n" + xyz +
                                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                      "0 0 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with pytest.raises(ibl.Error, match=r'two\.ply: not a valid PLY header: line 7: a second element "vertex"'):
        ibl.load_scene(tmp_path / "two.ply")


def test_a_million_copies_of_one_face_load_as_one_with_a_warning(tmp_path):
    # Quadratic in the copies before (3·10^4: 27 s), so 10^6 would not finish within the test's time.
    model = tmp_path / "copies.obj"
    model.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n" + "f 1 2 3\n" * 1_000_000 + "f 1 3 2\n")
    with pytest.warns(ibl.IblWarning, match="dropped 999999 duplicate faces"):
        scene = ibl.load_scene(model)
    assert scene.triangle_count() == 2  # the opposite turn is the sheet's other side, kept


def test_a_patch_size_that_would_need_millions_of_patches_is_refused_up_front(tmp_path, run_cli):
    job = small_job(tmp_path)
    for size in (0.001, 1e-9):
        spec = json.loads(job.read_text())
        spec["radiosity"]["patch_size"] = size
        job.write_text(json.dumps(spec))
        refused(run_cli("composite", job, "--out", tmp_path / "c.png"), "patch_size", "patches, more than the 1000000")


def test_integer_options_past_a_c_int_and_bad_command_lines_are_ibl_errors(run_cli, blender_probe):
    refused(run_cli("lights", blender_probe("sunset"), "--count", "2147483648"),
            "lights: argument --count: must be from -2147483648 to 2147483647")
    refused(run_cli("render", "--msaa", "99999999999999"), "render: argument --msaa")
    refused(run_cli("render", "--indirect-rays", "8", "--out", "x.png"), "render: argument --indirect-rays: must be 16 to 4096")
    refused(run_cli("render", "--indirect-spacing", "nan", "--out", "x.png"), "render: argument --indirect-spacing")
    refused(run_cli("render", "--longitude", "200", "--out", "x.png"), "--longitude 200: must be -180 to 180 degrees")
    refused(run_cli("nosuch"), "argument COMMAND: invalid choice: 'nosuch'")
    refused(run_cli("resample", blender_probe("sunset"), "x.exr"), "resample: the following arguments are required")


def test_times_and_angles_out_of_range(run_cli, blender_probe, tmp_path):
    refused(run_cli("render", "--sky-date", "9999-12-31", "--sky-time", "23:59:59-12:00", "--out", tmp_path / "a.png"),
            "--sky-date 9999-12-31", "years 1 to 9999")
    huge = run_cli("info", blender_probe("sunset"), "--rotation=1e308")
    assert huge.returncode == 0 and not re.search(r"\bnan\b", huge.stdout), huge.stdout
    # 1e308 degrees is a whole number of turns and the remainder fmod finds exactly.
    turned = run_cli("info", blender_probe("sunset"), f"--rotation={1e308 % 360.0!r}")
    assert huge.stdout == turned.stdout
    model = tmp_path / "tri.obj"
    model.write_text("v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n")
    refused(run_cli("render", model, "--camera=0,1,0:0,0,0", "--out", tmp_path / "b.png", "--size", "16x16"),
            "the up vector is zero or along the view direction")


def test_no_output_is_written_over_an_input(tmp_path, run_cli, blender_probe):
    probe = tmp_path / "p.exr"
    probe.write_bytes(blender_probe("sunset").read_bytes())
    (tmp_path / "link.exr").symlink_to(probe)
    before = digest(probe)
    refused(run_cli("resample", probe, probe, "--to", "latlong", "--width", "64"), "OUT is the probe")
    refused(run_cli("resample", tmp_path / "link.exr", tmp_path / "." / "p.exr", "--to", "latlong", "--width", "64"),
            "OUT is the probe")
    refused(run_cli("render", "--probe", probe, "--exr", probe, "--size", "16x16"), "the job's hdr is its probe")
    refused(run_cli("lights", probe, "--json", probe), "--json is the probe")
    assert digest(probe) == before
    display = tmp_path / "a.png"
    assert run_cli("tonemap", probe, display).returncode == 0
    shown = digest(display)
    refused(run_cli("tonemap", display, display), "OUT is the input")
    assert digest(display) == shown
    refused(run_cli("lights", probe, "--json", tmp_path / "x.json", "--preview", tmp_path / "x.json"),
            "--preview and --json are one file")
    assert not (tmp_path / "x.json").exists()

    job = small_job(tmp_path)
    inputs = {name: digest(tmp_path / name) for name in ("local.exr", "sky.exr", "job.json")}
    (tmp_path / "sky-link.exr").symlink_to(tmp_path / "sky.exr")
    for exr in ("local.exr", "sky.exr", "./sky.exr", "sky-link.exr"):
        refused(run_cli("composite", job, "--exr", tmp_path / exr), "is a file of job.json",
                "an output may not overwrite an input")
    assert {name: digest(tmp_path / name) for name in inputs} == inputs


def test_a_composite_job_names_its_bad_field_and_writes_nothing(tmp_path, run_cli):
    job = small_job(tmp_path)
    base = json.loads(job.read_text())
    out = tmp_path / "out.exr"
    cases = [({"weights": {"near": "auto", "distant": 1}}, "job.json: weights.near: \"auto\" needs lamps"),
             ({"weights": {"near": 1e308}}, "job.json: weights.near: must be at most 1e6"),
             ({"camera": {**base["camera"], "up": [0, 0, 0]}}, "job.json: camera.up: the up vector is zero"),
             ({"camera": {**base["camera"], "target": base["camera"]["position"]}},
              "job.json: camera.target: is the camera's position"),
             ({"lamps": [{"model": "box.obj", "light_parts": ["box"]}]},
              "job.json: lamps[0].light_parts: unknown field (expected one of: model, translation"),
             ({"radiosity": {"patch_sise": 0.3}}, "job.json: radiosity.patch_sise: unknown field")]
    for change, message in cases:
        job.write_text(json.dumps({**base, **change}))
        refused(run_cli("composite", job, "--exr", out, "--out", tmp_path / "out.png"), message)
        assert not out.exists()
    local = np.full((48, 64, 3), 0.2, np.float32)
    local[3, 5, 1] = np.nan
    ibl.write_image(ibl.Image.from_array(local), tmp_path / "local.exr")
    job.write_text(json.dumps(base))
    refused(run_cli("composite", job, "--exr", out), "job.json: local_image: local.exr: 1 pixel value is NaN")
    assert not out.exists()


def test_a_job_file_with_a_number_past_a_double_is_invalid_json(tmp_path, run_cli):
    # fuzz_job_files' find: nlohmann's out_of_range was not caught, and terminate() ended the process.
    (tmp_path / "job.json").write_text('{"local_image": 8' + "8" * 60 + 'e888}')
    refused(run_cli("composite", tmp_path / "job.json", "--out", tmp_path / "c.png"), "job.json: not valid JSON",
            "number overflow")
    (tmp_path / "render.json").write_text('{"render": {"width": 1e999}}')
    refused(run_cli("render", "--job", tmp_path / "render.json"), "render.json: not valid JSON")


@pytest.mark.parametrize("name, header", [("huge.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 200000 +X 400000\n"),
                                          ("huge.pfm", b"PF\n400000 200000\n-1.0\n")])
def test_an_absurd_image_header_is_refused_naming_the_file(tmp_path, run_cli, name, header):
    (tmp_path / name).write_bytes(header)
    refused(run_cli("info", tmp_path / name), f"{name}: image of 400000x200000x3 floats is too large")


def test_a_temporary_a_killed_writer_left_is_removed_by_the_next_write(tmp_path, run_cli):
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    stale = tmp_path / f"a.png.partial-{gone.pid}"
    stale.write_bytes(b"half a picture")
    assert run_cli("render", "--out", tmp_path / "a.png", "--size", "16x16").returncode == 0
    assert not stale.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]
