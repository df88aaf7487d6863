"""Reading a report page's figures back (tests of docs/report.md's pages): each figure's plotly JSON, and
plotly's arrays (a list, or the binary form) as numpy arrays. ``import report_json``: tests/conftest.py
registers it (pytest runs with ``--import-mode=importlib``, so tests/ is not on sys.path)."""

import base64
import json
import re

import numpy as np


def figures(text):
    """Every figure's ``{"data", "layout"}`` dict, in the page's order."""
    return [json.loads(f) for f in re.findall(r'const f=(\{.*?\});Plotly.newPlot\(', text)]


def by_title(text):
    """``{title: figure}`` of a page's figures."""
    return {f["layout"]["title"]["text"]: f for f in figures(text)}


def array(v):
    """A plotly JSON array as floats: a list (None: NaN), or the binary form ``{"dtype", "bdata"[, "shape"]}``;
    a list of text as it is."""
    if isinstance(v, dict):
        a = np.frombuffer(base64.b64decode(v["bdata"]), dtype=v["dtype"]).astype(float)
        return a.reshape([int(n) for n in str(v["shape"]).split(",")]) if "shape" in v else a
    if any(isinstance(x, str) for x in v):
        return np.asarray(v)
    return np.array([np.nan if x is None else x for x in v], float)

