"""The rose diagram against distributions whose densities are known in closed form: directions
uniform on the sphere give the uniform density 1 / (2 pi) in every bin of a vertical plane
(within the sampling error of the count); vertical directions fall in the two bins about 90
and 270 degrees alone, each with density 1 / (2 x bin width); the per-bin mean of a value that
is a function of the angle returns that function."""
import math

import emdem.fabric as fabric
import numpy as np


def test_isotropic_directions_give_a_uniform_density():
    rng = np.random.default_rng(3)
    n = 200000
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    centres, density, _ = fabric.rose(d, bins=36)
    width = 2 * math.pi / 36
    assert np.isclose(np.sum(density) * width, 1.0)
    # each bin holds 2 n (planes) x 2 (both ways) / 36 counts of 4 n: relative error 1/sqrt(count)
    rel = 1 / math.sqrt(4 * n / 36)
    assert np.all(np.abs(density * 2 * math.pi - 1) < 5 * rel)


def test_vertical_directions_fill_the_vertical_bins_only():
    d = np.tile([0.0, 0.0, 1.0], (10, 1))
    d[::2] *= -1  # the sign of an axis does not matter
    centres, density, mean = fabric.rose(d, bins=36, values=np.full(10, 2.5))
    width = 2 * math.pi / 36
    full = np.nonzero(density)[0]
    assert [round(math.degrees(centres[k])) for k in full] == [95, 275]
    assert np.allclose(density[full], 1 / (2 * width))
    assert np.allclose(mean[full], 2.5) and np.all(np.isnan(np.delete(mean, full)))


def test_mean_value_per_bin_follows_the_angle():
    ang = np.linspace(0.01, math.pi - 0.01, 720)
    d = np.stack([np.cos(ang), np.zeros_like(ang), np.sin(ang)], axis=1)  # in the x-z plane
    value = np.sin(ang) ** 2
    centres, _, mean = fabric.rose(d, bins=18, values=value, planes=("xz",))
    width = 2 * math.pi / 18
    # the bin mean of sin^2 over a bin [a, a + w]: 1/2 - (sin 2(a + w) - sin 2a) / (4 w)
    a = centres - width / 2
    exact = 0.5 - (np.sin(2 * (a + width)) - np.sin(2 * a)) / (4 * width)
    assert np.allclose(mean, exact, atol=2e-3)


def test_branch_directions_point_from_first_to_second_point():
    snap = {"points": np.array([[0, 0, 0], [0, 0, 2], [1, 1, 1], [2, 1, 1]], dtype=np.float32),
            "lines": np.array([[0, 1], [2, 3]])}
    assert np.allclose(fabric.branch_directions(snap), [[0, 0, 1], [1, 0, 0]])


def test_overlaps_of_two_spheres():
    parts = {"points": np.array([[0, 0, 0], [1.5, 0, 0], [5, 5, 5]], dtype=np.float32),
             "radius": np.array([1.0, 0.5, 1.0], dtype=np.float32)}
    contacts = {"points": np.array([[0, 0, 0], [1.5, 0, 0]], dtype=np.float32), "lines": np.array([[0, 1]])}
    assert np.allclose(fabric.overlaps(parts, contacts), [(1.0 + 0.5 - 1.5) / 0.5])
    contacts["points"][1, 0] = 1.2
    parts["points"][1, 0] = 1.2
    assert np.allclose(fabric.overlaps(parts, contacts), [(1.5 - 1.2) / 0.5])
