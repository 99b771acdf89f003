"""ibl.Image and image files: numpy views without copies, copies in, files round trip."""

import gc

import numpy as np
import pytest

import ibl


def test_views_share_the_image_memory():
    image = ibl.Image(4, 3, 3)
    view = image.array
    assert view.shape == (3, 4, 3) and view.dtype == np.float32
    assert np.shares_memory(view, image.array)
    assert np.shares_memory(view, np.asarray(image))
    view[1, 2] = (1.0, 2.0, 3.0)
    assert tuple(np.asarray(image)[1, 2]) == (1.0, 2.0, 3.0)
    assert tuple(memoryview(image).shape) == (3, 4, 3)


def test_view_keeps_the_image_alive():
    image = ibl.Image(8, 2, 1)
    view = image.array
    buffer_view = np.asarray(image)
    view[:] = 7.0
    del image
    gc.collect()
    assert view.sum() == 7.0 * 16
    assert buffer_view.sum() == 7.0 * 16


def test_from_array_copies():
    a = np.arange(2 * 5 * 3, dtype=np.float64).reshape(2, 5, 3)
    image = ibl.Image.from_array(a)
    assert (image.width, image.height, image.channels) == (5, 2, 3)
    np.testing.assert_array_equal(image.array, a.astype(np.float32))
    assert not np.shares_memory(image.array, a)
    grey = ibl.Image.from_array(np.ones((3, 4)))
    assert grey.channels == 1 and grey.array.shape == (3, 4, 1)


def test_bad_image_sizes_raise_ibl_error():
    with pytest.raises(ibl.Error):
        ibl.Image.from_array(np.zeros(5))
    with pytest.raises(ibl.Error, match="channel"):
        ibl.Image.from_array(np.zeros((2, 2, 7)))
    with pytest.raises(ibl.Error):
        ibl.Image(0, 4, 3)
    assert issubclass(ibl.Error, RuntimeError)


def test_exr_round_trip(tmp_path):
    a = np.random.default_rng(1).random((16, 32, 3), dtype=np.float32) * 1000.0
    path = tmp_path / "round.exr"
    ibl.write_image(ibl.Image.from_array(a), path)
    back = ibl.read_image(path)
    assert not back.linearised_from_srgb
    np.testing.assert_allclose(back.image.array, a, rtol=1e-3)  # EXR may store half floats


def test_write_image_takes_arrays(tmp_path):
    path = tmp_path / "grey.png"
    ibl.write_image(np.full((4, 8, 3), 0.5), path, ibl.ImageEncoding.Srgb)
    with pytest.warns(ibl.IblWarning):
        back = ibl.read_image(path)
    assert back.image.width == 8 and back.image.height == 4
    np.testing.assert_allclose(back.image.array, 0.5, atol=0.01)


def test_missing_file_names_it(tmp_path):
    missing = tmp_path / "nowhere.exr"
    with pytest.raises(ibl.Error, match="nowhere.exr"):
        ibl.read_image(missing)
