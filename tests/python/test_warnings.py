"""Library warnings arrive as Python warnings of category ibl.IblWarning, from any thread."""

import concurrent.futures
import warnings

import numpy as np
import pytest

import ibl


def test_ldr_probe_warns_it_was_linearised_from_srgb(tmp_path):
    path = tmp_path / "ldr.png"
    ibl.write_image(np.full((32, 64, 3), 0.5), path, ibl.ImageEncoding.Srgb)
    with pytest.warns(ibl.IblWarning, match="(?i)srgb"):
        probe = ibl.Probe.load(path)
    assert probe.radiance.mean() == pytest.approx(0.5, abs=0.01)  # written sRGB-encoded, read back linear


@pytest.mark.parametrize("threads", [1, 2, 4])
def test_negative_pixels_warn_from_any_thread_count(threads):
    ibl.set_thread_count(threads)
    a = np.ones((512, 1024, 3), dtype=np.float32)
    a[10, 20] = (-1.0, 0.5, 0.5)
    with pytest.warns(ibl.IblWarning, match="negative"):
        probe = ibl.Probe.from_array(a)
    assert probe.radiance[10, 20, 0] == 0.0


def test_warnings_filtered_as_errors_raise():
    a = np.ones((32, 64, 3), dtype=np.float32)
    a[0, 0, 0] = -1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error", ibl.IblWarning)
        with pytest.raises(ibl.IblWarning):
            ibl.Probe.from_array(a)
    # The library is usable afterwards.
    assert ibl.Probe.from_array(np.abs(a)).width == 64
    assert issubclass(ibl.IblWarning, UserWarning)


def test_warnings_from_concurrent_python_threads():
    """Each call releases the GIL and the handler takes it back: no deadlock, no lost warning."""
    a = np.ones((256, 512, 3), dtype=np.float32)
    a[3, 4, 2] = -0.5
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ibl.IblWarning)
        with concurrent.futures.ThreadPoolExecutor(4) as pool:
            probes = list(pool.map(lambda i: ibl.Probe.from_array(a, name=f"probe {i}"), range(8)))
    assert len(probes) == 8
    names = sorted(str(w.message).split(":")[0] for w in caught if issubclass(w.category, ibl.IblWarning))
    assert names == sorted(f"probe {i}" for i in range(8))
