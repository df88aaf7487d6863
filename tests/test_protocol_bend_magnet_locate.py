"""Every result of ``bend``, ``bend --moves``, ``magnet`` and ``locate`` follows the result protocol:
a name, a status word, a table, figures drawn on demand, time series with ``time_s`` first, and JSON-ready
``to_dict()`` keys that carry a unit suffix wherever they name a quantity."""

import json

import pytest
from matplotlib.figure import Figure

from axislab import examples
from axislab.bending import bend_report, moves_report
from axislab.locate import locate_report
from axislab.locate.scenario import from_dict
from axislab.magnet import magnet_report
from axislab.motion import sensitivity_curve, zv
from axislab.plot import unmanaged
from axislab.results import Result, has_unit_suffix, jsonable, names_a_quantity


def _keys(d):
    if isinstance(d, dict):
        for k, v in d.items():
            yield k
            yield from _keys(v)
    elif isinstance(d, list):
        for x in d:
            yield from _keys(x)


REPORTS = {
    "bend": lambda: bend_report(seed=1),
    "bend batch": lambda: bend_report(angles=[30], parts=2),
    "bend --moves": lambda: moves_report(sinusoids=(0.5,)),
    "magnet": lambda: magnet_report(examples.path("clamp-magnet.toml")),
    "locate": lambda: locate_report(from_dict({"intensities": [1.0, 2.0],
                                               "methods": ["half_range", "local_swing_autorange"]})),
}


@pytest.mark.parametrize("which", list(REPORTS))
def test_every_result_follows_the_protocol(which):
    report = REPORTS[which]()
    json.dumps(report.to_dict(), allow_nan=False)
    names = [r.name for r in report.results]
    assert len(set(names)) == len(names), names
    with unmanaged():   # bare figures: none is kept by pyplot
        assert all(isinstance(f, Figure) for f in report.figures().values())
        for r in [*report.results, sensitivity_curve(zv(5.0))]:
            assert isinstance(r, Result) and isinstance(r.name, str) and r.name
            assert isinstance(r.status, str) and " " not in r.status
            assert isinstance(r.table(), str)
            assert all(isinstance(f, Figure) for f in r.figures().values())
            cols = r.timeseries()
            if cols is not None:
                assert list(cols)[0] == "time_s" and len({len(c) for c in cols.values()}) == 1
                assert all(has_unit_suffix(k) or not names_a_quantity(k) for k in cols)
            d = jsonable(r.to_dict())
            assert d["name"] == r.name and d["status"] == r.status
            for k in _keys(d):
                assert has_unit_suffix(k) or not names_a_quantity(k), (type(r).__name__, k)
    assert report.exit_code == (0 if all(r.ok for r in report.results) else 3)
