"""ibl.tonemap from Python, the `tonemap` command, and agreement with Debian's pfstmo on real probes.

The peers (pfstmo_reinhard02, pfstmo_drago03, with pfsin/pfsout) output linear luminance-mapped
RGB; we compare the displayed luminance: the luminance of each result clamped to [0, 1], encoded
with sRGB, in 8-bit code values (docs/tone-mapping.md, "Peer comparison").
"""

import subprocess

import numpy as np
import pytest

import ibl

PEER_TOOLS = ("pfsin", "pfsout", "pfstmo_reinhard02", "pfstmo_drago03")


def srgb(v):
    v = np.clip(v, 0.0, 1.0)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055)


def srgb_decode(v):
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def luminance(rgb):
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]


def grey(values):
    a = np.asarray(values, dtype=np.float32)
    return np.repeat(a[..., None], 3, axis=-1)


# --- the Python API ---------------------------------------------------------------------------------


def test_tonemap_returns_display_array_from_array_or_image():
    hdr = grey([[0.5, 8.0]])
    out = ibl.tonemap(hdr)
    assert out.shape == (1, 2, 3) and out.dtype == np.float32
    assert out[0, 1, 0] == pytest.approx(1.0, abs=1e-6)  # the image's largest luminance is white
    same = ibl.tonemap(ibl.Image.from_array(hdr), ibl.ToneOperator.Reinhard)
    np.testing.assert_array_equal(out, same)
    # reinhard, eq. 4: L = 0.18 Y / Y_avg.
    L, Lw = 0.18 * 0.5 / 2.0, 0.18 * 8.0 / 2.0
    assert out[0, 0, 1] == pytest.approx(ibl.linear_to_srgb(L * (1 + L / Lw**2) / (1 + L)), abs=1e-6)


def test_every_operator_by_name_gives_values_in_unit_range():
    rng = np.random.default_rng(7)
    hdr = (np.exp(rng.normal(0, 3, size=(40, 60, 3)))).astype(np.float32)
    names = [ibl.tone_operator_name(op) for op in ibl.all_tone_operators()]
    assert names == ["gamma", "exposure", "reinhard", "reinhard-local", "drago", "aces", "neutral"]
    for name in names:
        out = ibl.tonemap(hdr, name, auto_exposure=True)
        assert out.shape == (40, 60, 3)
        assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0, name
        assert 0.05 < out.mean() < 0.95, name


def test_gamma_operator_uses_the_first_papers_gamma():
    out = ibl.tonemap(grey([[0.25, 3.0]]), "gamma")
    assert out[0, 0, 0] == pytest.approx(0.25 ** (1 / 1.8), abs=1e-6)
    assert out[0, 1, 0] == 1.0
    out = ibl.tonemap(grey([[0.25]]), "gamma", gamma=2.2, exposure=1.0)
    assert out[0, 0, 0] == pytest.approx(0.5 ** (1 / 2.2), abs=1e-6)


def test_parameters_reach_the_operators():
    hdr = grey([[0.5, 4.0, 32.0]])
    white = ibl.tonemap(hdr, "reinhard", white=0.18 * 4.0 / 4.0)  # log average 4: the middle pixel's L
    assert white[0, 1, 0] == pytest.approx(1.0, abs=1e-6)
    assert not np.allclose(ibl.tonemap(hdr, "drago", bias=0.7), ibl.tonemap(hdr, "drago", bias=0.95))
    assert not np.allclose(ibl.tonemap(hdr, "reinhard", key=0.09), ibl.tonemap(hdr, "reinhard", key=0.36))
    auto = ibl.tonemap(hdr, "reinhard", auto_key=True)
    stats = ibl.luminance_statistics(hdr)
    assert np.allclose(auto, ibl.tonemap(hdr, "reinhard", key=ibl.estimate_key(stats)), atol=1e-6)
    colour = np.array([[[0.4, 0.2, 0.1]]], dtype=np.float32)
    assert np.ptp(ibl.tonemap(colour, "drago", saturation=0.0)) == pytest.approx(0.0, abs=1e-6)


def test_bad_input_raises_or_warns():
    with pytest.raises(ibl.Error, match=r"unknown tone mapping operator \"filmic\"; valid operators: gamma, "):
        ibl.tonemap(grey([[1.0]]), "filmic")
    with pytest.raises(ibl.Error, match=r"key must be in \(0, 1\], got 2"):
        ibl.tonemap(grey([[1.0]]), key=2.0)
    with pytest.raises(ibl.Error, match=r"bias must be in \(0, 1\]"):
        ibl.tonemap(grey([[1.0]]), "drago", bias=0.0)
    with pytest.raises(ibl.Error, match=r"scales must be in \[1, 12\]"):
        ibl.tonemap(grey([[1.0]]), "reinhard-local", scales=20)
    with pytest.raises(TypeError):
        ibl.tonemap(grey([[1.0]]), "reinhard", keyy=0.2)
    bad = grey([[1.0, np.nan, 2.0]])
    with pytest.raises(ibl.Error, match=r"1 pixel is NaN or infinite \(first at x=1, y=0\)"):
        ibl.tonemap(bad)
    with pytest.raises(ibl.Error, match="size must be positive, got 4x0"):
        ibl.tonemap(np.zeros((0, 4, 3), dtype=np.float32))
    with pytest.warns(ibl.IblWarning, match="negative values"):
        out = ibl.tonemap(grey([[-1.0, 1.0]]))
    assert out[0, 0, 0] == 0.0
    with pytest.warns(ibl.IblWarning, match="black everywhere"):
        out = ibl.tonemap(np.zeros((4, 4, 3), dtype=np.float32), "drago")
    assert not out.any()


# --- the command line -------------------------------------------------------------------------------


def test_cli_tonemaps_a_probe_to_png_jpeg_and_tiff(run_cli, data_file, tmp_path):
    probe = data_file("probes/stpeters_cross.hdr")
    png = tmp_path / "local.png"
    done = run_cli("tonemap", probe, png, "--op", "reinhard-local", "--key", "0.18", "--phi", "8",
                   "--epsilon", "0.05", "--saturation", "0.9")
    assert done.returncode == 0, done.stderr
    assert "wrote" in done.stdout
    with pytest.warns(ibl.IblWarning, match="read as sRGB and linearised"):
        written = ibl.read_image(png)
    assert written.linearised_from_srgb  # 8-bit, read back through the sRGB it was tagged with
    assert (written.image.width, written.image.height) == (768, 1024)
    # The PNG holds exactly the API's result, to 8 bits.
    expected = ibl.tonemap(ibl.read_image(probe).image, "reinhard-local", key=0.18, phi=8.0, epsilon=0.05,
                           saturation=0.9)
    decoded = srgb(np.asarray(written.image))
    assert np.max(np.abs(decoded - expected)) <= 0.5 / 255 + 1e-4

    for name, args in [("drago.jpg", ["--op", "drago", "--bias", "0.8"]),
                       ("gamma.tif", ["--op", "gamma", "--gamma", "2.0", "--exposure", "1"]),
                       ("drago.tif", ["--op", "drago", "--gamma", "2.0"]),  # --gamma is the gamma operator's only
                       ("auto.png", ["--op", "reinhard", "--key", "auto", "--white", "4"]),
                       ("aces.png", ["--op", "aces", "--auto-exposure"])]:
        done = run_cli("tonemap", probe, tmp_path / name, *args)
        assert done.returncode == 0, done.stderr
        assert (tmp_path / name).stat().st_size > 1000
    # TIFF, like PNG, holds the display-encoded values in 8 bits, tagged sRGB.
    for name, op, params in [("gamma.tif", "gamma", {"gamma": 2.0, "exposure": 1.0}), ("drago.tif", "drago", {})]:
        with pytest.warns(ibl.IblWarning, match="read as sRGB and linearised"):
            written = ibl.read_image(tmp_path / name)
        expected = ibl.tonemap(ibl.read_image(probe).image, op, **params)
        assert np.max(np.abs(srgb(np.asarray(written.image)) - expected)) <= 0.5 / 255 + 1e-4


def test_cli_errors_exit_2(run_cli, data_file, tmp_path):
    probe = data_file("probes/stpeters_cross.hdr")
    done = run_cli("tonemap", probe, tmp_path / "out.png", "--op", "drago", "--bias", "1.5")
    assert done.returncode == 2
    assert "ibl: error: tone mapping: bias must be in (0, 1], got 1.5" in done.stderr
    done = run_cli("tonemap", probe, tmp_path / "out.exr")
    assert done.returncode == 2 and "ibl: error:" in done.stderr and "display image" in done.stderr
    done = run_cli("tonemap", tmp_path / "missing.hdr", tmp_path / "out.png")
    assert done.returncode == 2 and "ibl: error:" in done.stderr
    done = run_cli("tonemap", probe, tmp_path / "out.png", "--op", "filmic")
    assert done.returncode == 2 and "invalid choice" in done.stderr


# --- peers: Debian's pfstmo -------------------------------------------------------------------------

# Real probes without empty regions: pfstmo averages black pixels into its log average (with an
# absolute delta), we leave them out, so on cross and angular layouts the two differ by design.
# Those probes are compared after resampling to lat-long, which has no empty region.
PEER_PROBES = [
    ("probes/grace_latlong.exr", None),
    ("probes/KernerEnvLatLong.exr", None),
    ("probes/StageEnvLatLong.exr", None),
    ("probes/stpeters_cross.hdr", "latlong"),
    ("probes/rnl_probe.hdr", "latlong"),
]

# (our operator and parameters, the peer's command, tolerances on the displayed luminance in 8-bit
# code values: median, 95th percentile, 99th percentile). The global operators agree to rounding;
# the local one differs where pfstmo's pyramid approximation of the Gaussians (and its choice of
# scale) does, along strong edges (docs/tone-mapping.md).
PEER_CASES = [
    ("reinhard", {"key": 0.18}, ["pfstmo_reinhard02", "--key", "0.18"], (0.25, 0.5, 0.5)),
    ("reinhard", {"key": 0.36}, ["pfstmo_reinhard02", "--key", "0.36"], (0.25, 0.5, 0.5)),
    ("reinhard-local", {"key": 0.18, "phi": 8.0},
     ["pfstmo_reinhard02", "--scales", "--key", "0.18", "--phi", "8"], (2.0, 18.0, 28.0)),
    ("drago", {"bias": 0.85}, ["pfstmo_drago03", "--bias", "0.85"], (0.25, 0.5, 0.5)),
    ("drago", {"bias": 0.7}, ["pfstmo_drago03", "--bias", "0.7"], (0.25, 0.5, 0.5)),
]


def peer_input(data_file, relative, resample_to):
    """The probe as linear RGB, negatives at zero (pfstmo has no answer for negative luminance),
    scaled to a log-average luminance of 1 (pfstmo's absolute delta then is negligible)."""
    path = data_file(relative)
    if resample_to:
        probe = ibl.Probe.load(path)
        image = np.asarray(probe.resampled(resample_to, 1024, 512, 2).radiance)
    else:
        image = np.asarray(ibl.read_image(path).image)
    image = np.maximum(image, 0.0)
    return np.ascontiguousarray(image / ibl.luminance_statistics(image).log_average, dtype=np.float32)


def run_peer(image, command, work):
    source, result = work / "in.exr", work / "out.pfm"
    ibl.write_image(image, source)
    pipeline = f"pfsin {source} | {' '.join(command)} | pfsout {result}"
    subprocess.run(pipeline, shell=True, check=True, capture_output=True, timeout=300)
    return np.asarray(ibl.read_image(result).image)


def displayed_luminance_difference(ours, theirs, source):
    """|sRGB(Y(ours)) - sRGB(Y(theirs))| in code values over pixels with light (pfstmo gives 0/0 on black)."""
    ours_y = luminance(np.clip(srgb_decode(ours), 0.0, 1.0))
    theirs_y = luminance(np.clip(np.nan_to_num(theirs), 0.0, 1.0))
    valid = luminance(source) > 0
    return 255.0 * np.abs(srgb(ours_y) - srgb(theirs_y))[valid]


@pytest.mark.parametrize("relative,resample_to", PEER_PROBES)
def test_agrees_with_pfstmo_on_real_probes(data_file, require_programs, tmp_path, relative, resample_to):
    require_programs(*PEER_TOOLS)
    image = peer_input(data_file, relative, resample_to)
    for op, params, command, (median, p95, p99) in PEER_CASES:
        theirs = run_peer(image, command, tmp_path)
        assert theirs.shape == image.shape
        d = displayed_luminance_difference(ibl.tonemap(image, op, **params), theirs, image)
        got = (np.median(d), np.percentile(d, 95), np.percentile(d, 99))
        assert got[0] <= median and got[1] <= p95 and got[2] <= p99, (
            f"{relative} {op} {params}: median {got[0]:.2f}, p95 {got[1]:.2f}, p99 {got[2]:.2f} code values")


def test_pfstmo_depends_on_units_and_we_do_not(data_file, require_programs, tmp_path):
    """pfstmo's log average adds an absolute delta (1e-5 reinhard02, 1e-4 drago03): on a probe stored
    in small units (grace_latlong's log average is about 1e-3) its result shifts; ours does not."""
    require_programs(*PEER_TOOLS)
    normalised = peer_input(data_file, "probes/grace_latlong.exr", None)
    raw = normalised * np.float32(1e-3)
    ours_raw, ours_normalised = ibl.tonemap(raw, "drago"), ibl.tonemap(normalised, "drago")
    assert np.max(np.abs(ours_raw - ours_normalised)) < 1e-4
    theirs_raw = run_peer(raw, ["pfstmo_drago03"], tmp_path)
    theirs_normalised = run_peer(normalised, ["pfstmo_drago03"], tmp_path)
    shift = np.median(displayed_luminance_difference(srgb(np.clip(theirs_raw, 0, 1)), theirs_normalised, raw))
    assert shift > 2.0  # code values


def test_gpu_pass_matches_the_cpu_within_one_code_value(data_file):
    hdr = ibl.Probe.load(data_file("probes/stpeters_cross.hdr")).resampled("latlong", 256, 128).radiance
    with ibl.HeadlessGLContext.create() as gl:
        for op in ("reinhard", "reinhard-local", "drago", "aces"):
            cpu = np.round(ibl.tonemap(hdr, op) * 255)
            gpu = np.round(ibl.tonemap(hdr, op, gpu=gl) * 255)
            assert np.max(np.abs(cpu - gpu)) <= 1, op
