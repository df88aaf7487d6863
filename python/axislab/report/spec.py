"""A plotly figure written straight as its JSON spec, for the report's biggest figures.

plotly's Python figure objects validate every property and deep-copy every array on the way to JSON:
for the compare-thesis page's 39 figures and 500 traces that is over a second of the page's time, spent
checking numbers that the page's own code made. :class:`Spec` holds the same ``{"data", "layout"}``
that plotly.js draws (https://plotly.com/javascript/reference/), with the few builders the report uses
(traces on a grid of panels sharing one x axis, horizontal lines, layout updates), and writes numpy
arrays in plotly.js's typed-array form ``{"dtype", "bdata"}`` (base64 of the raw bytes), as
``plotly.io.to_json`` does. The browser tests (tests/test_report_browser.py) draw every figure made so."""

from __future__ import annotations

import base64
import json

import numpy as np

#: numpy dtypes plotly.js reads as typed arrays, by their names in the spec.
_DTYPES = {np.dtype(np.float32): "f4", np.dtype(np.float64): "f8", np.dtype(np.int32): "i4",
           np.dtype(np.int16): "i2", np.dtype(np.int8): "i1", np.dtype(np.uint8): "u1", np.dtype(np.uint32): "u4"}


def _encode(o):
    """``json.dumps`` default: a numpy array as a typed array, numpy scalars as numbers."""
    if isinstance(o, np.ndarray):
        a = np.ascontiguousarray(o)
        if a.dtype == np.int64:
            a = a.astype(np.float64)      # plotly.js has no 64-bit integer arrays
        if a.dtype not in _DTYPES:
            return a.tolist()
        spec = {"dtype": _DTYPES[a.dtype], "bdata": base64.b64encode(a.astype(a.dtype.newbyteorder("<"))
                                                                    .tobytes()).decode("ascii")}
        if a.ndim > 1:
            spec["shape"] = ", ".join(str(n) for n in a.shape)
        return spec
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"{type(o).__name__} is not JSON serialisable")


def _merge(into, new):
    """Merge the dict ``new`` into ``into``, nested dicts key by key (as plotly's ``update``)."""
    for k, v in new.items():
        if isinstance(v, dict) and isinstance(into.get(k), dict):
            _merge(into[k], v)
        else:
            into[k] = v


class Spec:
    """A figure as plotly.js's ``{"data": [...], "layout": {...}}``, optionally a column of ``rows``
    panels that share the x axis (zoom one, all follow) with ``titles`` above them.

    Examples
    --------
    >>> f = Spec(rows=2, titles=["a", "b"])
    >>> f.add_trace({"type": "scatter", "x": np.arange(3.0), "y": np.zeros(3)}, row=2)
    >>> f.data[0]["xaxis"], f.data[0]["yaxis"], f.layout["xaxis2"]["matches"]
    ('x2', 'y2', 'x')
    >>> '"bdata"' in f.to_json()
    True
    """

    def __init__(self, rows=1, titles=(), vertical_spacing=0.04, row_heights=None):
        self.data, self.layout, self.rows = [], {"template": _template()}, rows
        if rows == 1:
            return
        heights = np.asarray(row_heights if row_heights is not None else [1.0] * rows, float)
        heights = heights / heights.sum() * (1.0 - vertical_spacing * (rows - 1))
        top = 1.0
        annotations = []
        for r in range(1, rows + 1):
            lo = max(0.0, top - heights[r - 1])
            n = "" if r == 1 else str(r)
            self.layout[f"yaxis{n}"] = {"domain": [lo, top], "anchor": f"x{n}"}
            self.layout[f"xaxis{n}"] = {"anchor": f"y{n}", "showticklabels": r == rows}
            if r > 1:
                self.layout[f"xaxis{n}"]["matches"] = "x"
            if r - 1 < len(titles):
                annotations.append({"text": titles[r - 1], "x": 0.5, "xref": "paper", "y": top, "yref": "paper",
                                    "xanchor": "center", "yanchor": "bottom", "showarrow": False,
                                    "font": {"size": 16}})
            top = lo - vertical_spacing
        self.layout["annotations"] = annotations

    def _axes(self, row):
        n = "" if not row or row == 1 else str(row)
        return f"x{n}", f"y{n}"

    def add_trace(self, trace, row=None, col=None):
        """Add a trace (a dict of plotly.js's trace attributes; ``type`` defaults to scatter) to panel
        ``row``."""
        t = dict(trace)
        t.setdefault("type", "scatter")
        if self.rows > 1:
            t["xaxis"], t["yaxis"] = self._axes(row)
        self.data.append(t)

    def add_hline(self, y, line=None, row=None, col=None):
        """A horizontal line at ``y`` across panel ``row``."""
        x, yax = self._axes(row) if self.rows > 1 else ("x", "y")
        self.layout.setdefault("shapes", []).append(
            {"type": "line", "xref": f"{x} domain", "x0": 0, "x1": 1, "yref": yax, "y0": y, "y1": y,
             "line": line or {}})

    def update_layout(self, **layout):
        """Merge plotly.js layout attributes (nested dicts merge key by key)."""
        _merge(self.layout, layout)

    def update_xaxes(self, row=None, col=None, **axis):
        """Merge attributes into the x axis of panel ``row`` (``title_text`` sets its title)."""
        x, _ = self._axes(row)
        key = "xaxis" + x[1:]
        if "title_text" in axis:
            axis["title"] = {"text": axis.pop("title_text")}
        _merge(self.layout.setdefault(key, {}), axis)

    def to_json(self):
        """The figure's JSON, arrays as typed arrays."""
        return json.dumps({"data": self.data, "layout": self.layout}, default=_encode, separators=(",", ":"))


_TEMPLATE = None


def _template():
    """plotly's default template (the look of the report's other figures), read once."""
    global _TEMPLATE
    if _TEMPLATE is None:
        import plotly.io as pio

        _TEMPLATE = json.loads(json.dumps(pio.templates[pio.templates.default].to_plotly_json(), default=_encode))
    return _TEMPLATE
