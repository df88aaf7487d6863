"""Path error by the indexed search (axislab._core.distance_to_polyline) against the exhaustive search
and an independent numpy brute force, on real runs: the thesis's corner, its circle and a G-code part."""

import pathlib

import numpy as np
import pytest

from axislab import _core
from axislab.contour import contour_report

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "python" / "axislab" / "data" / "examples"


def numpy_brute(points, path, chunk=256):
    """Distance from each point to the polyline, every point against every segment (numpy, no index)."""
    a, b = path[:-1], path[1:]
    if len(path) == 1:
        a = b = path
    ab = b - a
    ss = np.sum(ab * ab, axis=1)
    out = np.empty(len(points))
    for i in range(0, len(points), chunk):
        p = points[i:i + chunk, None, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.where(ss > 0, np.sum((p - a) * ab, axis=2) / np.where(ss > 0, ss, 1.0), 0.0)
        t = np.clip(t, 0.0, 1.0)
        d = p - (a + t[..., None] * ab)
        out[i:i + chunk] = np.sqrt(np.min(np.sum(d * d, axis=2), axis=1))
    return out


@pytest.fixture(scope="module")
def runs():
    out = []
    for name, controllers in (("ubc-corner-500rpm.toml", None), ("ubc-circle-3hz.toml", None),
                              ("ubc-gcode.toml", ["simple servo"])):
        out += contour_report(EXAMPLES / name, controllers=controllers).results
    return out


def test_real_runs_have_the_exhaustive_path_error(runs):
    assert {r.path.name for r in runs} >= {"corner program", "part program"}
    for r in runs:
        pos = np.ascontiguousarray(r.position, float)
        for path, indexed in ((r.slave_reference, r.path_error), (r.master, r.path_error_master)):
            path = np.ascontiguousarray(path, float)
            exhaustive = _core.distance_to_polyline(pos, path, exhaustive=True)
            assert np.max(np.abs(indexed - exhaustive)) <= 1e-9, r.name
            # The same floating-point formula over every segment: the same numbers.
            np.testing.assert_array_equal(indexed, exhaustive)


def test_real_runs_agree_with_a_numpy_brute_force(runs):
    for r in runs:
        pos = np.asarray(r.position, float)
        take = slice(None, None, max(1, len(pos) // 1500))     # a sample of the rows keeps this quick
        for path, indexed in ((r.slave_reference, r.path_error), (r.master, r.path_error_master)):
            d = numpy_brute(pos[take], np.asarray(path, float))
            np.testing.assert_allclose(indexed[take], d, rtol=0, atol=1e-9)


def test_degenerate_paths():
    rng = np.random.default_rng(3)
    pts = rng.normal(0, 100, (500, 3))
    for path in (np.zeros((1, 3)), np.zeros((40, 3)), np.repeat(rng.normal(0, 50, (30, 3)), 7, axis=0),
                 np.column_stack([np.cos(np.linspace(0, 40 * np.pi, 4001)) * 80,
                                  np.sin(np.linspace(0, 40 * np.pi, 4001)) * 80, np.zeros(4001)])):
        d = _core.distance_to_polyline(pts, np.ascontiguousarray(path))
        np.testing.assert_array_equal(d, _core.distance_to_polyline(pts, np.ascontiguousarray(path), exhaustive=True))
        np.testing.assert_allclose(d, numpy_brute(pts, path), rtol=0, atol=1e-9)


def test_one_to_five_dimensions():
    rng = np.random.default_rng(4)
    for n in range(1, 6):
        path = np.cumsum(rng.normal(0, 1, (800, n)), axis=0)
        pts = path[rng.integers(0, 800, 600)] + rng.normal(0, 2, (600, n))
        d = _core.distance_to_polyline(pts, path)
        np.testing.assert_array_equal(d, _core.distance_to_polyline(pts, path, exhaustive=True))
        np.testing.assert_allclose(d, numpy_brute(pts, path), rtol=0, atol=1e-9)
