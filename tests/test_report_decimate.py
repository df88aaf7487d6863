"""The report's decimation (axislab.report.decimate.envelope): long series thinned to the min/max of
pixel columns, with every peak kept where a screen can show it."""

import numpy as np
import pytest

from axislab.report.decimate import chatters, column_bounds, envelope


def _series():
    rng = np.random.default_rng(7)
    t = np.linspace(0, 10, 50_001)
    chatter = np.where(np.arange(len(t)) % 2, 1.0, -1.0)             # a limit cycle: a peak every other sample
    return {
        "noise": rng.normal(size=30_001),
        "chatter on a ramp": t + 0.3 * chatter,
        "path error with spikes": np.abs(np.sin(3 * t)) * 5 + (rng.random(len(t)) < 1e-3) * 40,
        "steps": np.floor(t),
    }


@pytest.mark.parametrize("name", list(_series()))
@pytest.mark.parametrize("columns", [1, 7, 500, 2000])
def test_every_column_keeps_its_extremes_and_every_peak_is_covered(name, columns):
    y = _series()[name]
    k = envelope(y, columns)
    assert len(k) <= 2 * columns + 2 and np.all(np.diff(k) > 0) and k[0] == 0 and k[-1] == len(y) - 1
    # The columns, computed here independently of the code under test: equal runs of samples.
    edges = np.linspace(0, len(y), columns + 1).astype(int)
    for a, b in zip(edges[:-1], edges[1:]):
        mine = k[(k >= a) & (k < b)]
        assert y[mine].max() == y[a:b].max() and y[mine].min() == y[a:b].min()
    # Every local maximum lies below a kept sample of its own column (so the drawn envelope covers it).
    peaks = np.flatnonzero((y[1:-1] >= y[:-2]) & (y[1:-1] >= y[2:])) + 1
    col = np.searchsorted(edges, peaks, side="right") - 1
    top = np.array([y[k[(k >= edges[c]) & (k < edges[c + 1])]].max() for c in range(columns)])
    assert np.all(y[peaks] <= top[col])
    assert y[k].max() == y.max() and y[k].min() == y.min()


def test_a_short_series_is_kept_whole():
    y = np.arange(10.0)
    assert envelope(y, columns=4).tolist() == list(range(10))
    assert len(envelope(np.arange(11.0), columns=4)) < 11


def test_the_isolated_spike_survives_a_thousandfold_thinning():
    y = np.zeros(1_000_000)
    y[123_457] = 1.0
    k = envelope(y, columns=500)
    assert 123_457 in k and len(k) <= 1002


@pytest.mark.parametrize("name", list(_series()))
def test_the_columns_bounds_span_each_columns_samples_and_its_mean(name):
    y = _series()[name]
    columns = 300
    edges, low, high, mean = column_bounds(y, columns)
    mine = np.linspace(0, len(y), columns + 1).astype(int)      # independent of the code under test
    assert edges.tolist() == mine.tolist()
    for c, (a, b) in enumerate(zip(mine[:-1], mine[1:])):
        assert low[c] == y[a:b].min() and high[c] == y[a:b].max() and np.isclose(mean[c], y[a:b].mean())


def test_chatter_is_told_from_a_smooth_or_slowly_switching_series():
    t = np.linspace(0.0, 1.0, 20_000)
    assert not chatters(np.sin(2 * np.pi * 3 * t))                              # smooth
    assert not chatters(np.round(400 * np.sin(2 * np.pi * 3 * t)))             # quantised: 1 count steps
    assert not chatters(np.sign(np.sin(2 * np.pi * 20 * t)))                    # a switch every 500 samples
    assert chatters(10.0 * (-1.0) ** np.arange(t.size))                         # at its limits every sample
    spikes = np.sin(2 * np.pi * 3 * t)
    spikes[::37] += 3.0                                                          # one-sample spikes (a D term)
    assert chatters(spikes)
    assert chatters(np.sin(2 * np.pi * 3 * t) + 0.4 * (-1.0) ** np.arange(t.size))
    assert not chatters(np.zeros(20_000)) and not chatters(np.arange(2.0))      # flat; too short to reverse


def test_a_chattering_series_is_drawn_as_a_band_that_holds_it():
    import plotly.graph_objects as go

    from axislab.report.traces import add_series

    t = np.linspace(0.0, 2.0, 50_000)
    y = np.sin(2 * np.pi * t) + 0.3 * (-1.0) ** np.arange(t.size)           # a limit cycle at the sample rate
    fig = go.Figure()
    assert add_series(fig, t, y, name="u", colour="#2E91E5", columns=1000) == "band"
    high, low, mid = fig.data
    assert low.fill == "tonexty" and {tr.legendgroup for tr in fig.data} == {"u"}
    assert [tr.showlegend for tr in fig.data] == [False, False, True]
    assert np.isclose(max(high.y), y.max(), rtol=1e-6) and np.isclose(min(low.y), y.min(), rtol=1e-6)
    assert np.all(np.asarray(low.y) <= np.asarray(mid.y)) and np.all(np.asarray(mid.y) <= np.asarray(high.y))
    smooth = go.Figure()
    assert add_series(smooth, t, np.sin(2 * np.pi * t), name="v", colour="#2E91E5") == "line"
    assert len(smooth.data) == 1
