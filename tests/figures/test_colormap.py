"""The colour map of the weights (Fig. 5) and the tone mapping."""

import numpy as np

from localbalance.figures.colormap import CLAMP, alpha_to_rgb, excluded, simplex, weights_to_rgb
from localbalance.figures.tonemap import tonemap


def test_corners_and_centre_have_the_supplementals_colours():
    w = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1 / 3, 1 / 3, 1 / 3], [0.5, 0.5, 0]])
    expected = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, 1, 0]]  # red green blue white yellow
    np.testing.assert_allclose(weights_to_rgb(w), expected)


def test_two_strategies_lie_on_the_red_yellow_green_diagonal():
    rgb = alpha_to_rgb(np.linspace(0, 1, 11))
    assert (rgb[:, 2] == 0).all()
    assert (rgb.max(axis=1) == 1).all()
    np.testing.assert_allclose(weights_to_rgb(np.array([[0.7, 0.3]])), alpha_to_rgb(np.array([0.3])))
    assert (np.diff(rgb[:, 1]) >= 0).all() and (np.diff(rgb[:, 0]) <= 0).all()


def test_clamp_excludes_weights_below_a_tenth():
    w = np.array([[0.8, 0.1, 0.1], [0.85, 0.1, 0.05], [1 / 3, 1 / 3, 1 / 3]])
    assert excluded(w).tolist() == [False, True, False]
    grid, inside = simplex(101)
    np.testing.assert_allclose(grid[inside].sum(axis=-1), 1.0)
    share = excluded(grid[inside], CLAMP).mean()
    assert 0.4 < share < 0.6  # 1 - (1 - 3*0.1)^2 = 0.51 of the triangle


def test_tonemap_is_srgb_encoding_after_exposure():
    rgb = np.array([[[0.0, 0.0031308, 1.0]]])
    out = tonemap(rgb)
    np.testing.assert_allclose(out[0, 0], [0.0, 12.92 * 0.0031308, 1.0], rtol=1e-4)
    np.testing.assert_allclose(tonemap(rgb / 4, exposure=2), out, rtol=1e-6)
    np.testing.assert_allclose(tonemap(np.array([[[5.0, np.nan, -1.0]]])), [[[1.0, 0.0, 0.0]]])
