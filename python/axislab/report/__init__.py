"""``axislab report SCENARIO -o REPORT.html``: a scenario's results as one self-contained interactive
HTML page (docs/report.md). The scenario's tables decide its kind: a contour scenario (``[machine]``,
``[[path]]`` and ``[[controller]]`` of the state line's kinds) or a compare scenario (a ``[[controller]]``
of a reference kind: P, PID, CCC, ZPETC, IKF, planned feed) gives the contour page; one with a
``[sweep]`` table, the sweep page; each kind's page is a module named in :data:`PAGES`."""

from __future__ import annotations

import dataclasses
import os

from axislab.exceptions import InputError
from axislab.results import Result

#: The page module (in this package) of each kind of scenario a report covers: each has ``sections(page,
#: report, progress)``, drawing the scenario's report, and, unless :data:`REPORTS` names the library's
#: function that makes that report, ``run(path, kind, progress)``, returning it.
PAGES = {"design": "design_page", "sweep": "sweep_page", "compare": "contour_page", "contour": "contour_page",
         "identify": "identify_page", "bend": "bend_page", "magnet": "magnet_page", "locate": "locate_page",
         "size": "size_page", "actuator": "actuator_page", "tune": "tune_page"}
KINDS = tuple(PAGES)
#: The library's report function (``module:function``) of each kind whose page draws the report of the
#: scenario file alone; the page modules of the other kinds have a ``run``.
REPORTS = {"bend": "axislab.bending.report:bend_report", "magnet": "axislab.magnet.report:magnet_report",
           "locate": "axislab.locate.report:locate_report", "size": "axislab.sizing.report:size_report",
           "actuator": "axislab.actuators.report:actuator_report"}


def detect(data):
    """The kind of scenario whose TOML dict is ``data``, by its tables: ``"design"`` (a ``[plant]`` with
    ``[[loop]]``, ``[discretize]`` or ``[card]``), ``"sweep"``, ``"compare"``, ``"contour"`` (a
    ``[machine]``, ``[[path]]`` and ``[[controller]]``: a sweep with ``[sweep]``, a compare scenario when a
    controller is of a reference kind), ``"actuator"`` (``[actuator]``), ``"size"`` (``[load]`` and
    ``[move]``), ``"magnet"`` (``[core]`` or ``[coil]``), ``"locate"`` (``[casing]``, ``[sensor]`` or
    ``[[scan]]``), ``"bend"`` (``[material]``, ``[algorithm]``, ``[arm]`` or ``[gauge]``); None for none."""
    from axislab.contour.compare import REFERENCE_KINDS

    controllers = data.get("controller")
    if "plant" in data and any(k in data for k in ("loop", "discretize", "card")):
        return "design"
    if "machine" in data and "path" in data and isinstance(controllers, list):
        if "sweep" in data:
            return "sweep"
        if "tune" in data:
            return "tune"
        if any(isinstance(c, dict) and c.get("kind") in REFERENCE_KINDS for c in controllers):
            return "compare"
        return "contour"
    if "actuator" in data:
        return "actuator"
    if "load" in data and "move" in data:
        return "size"
    if "core" in data or "coil" in data:
        return "magnet"
    if any(k in data for k in ("casing", "sensor", "scan")):
        return "locate"
    if any(k in data for k in ("material", "algorithm", "arm", "gauge")):
        return "bend"
    return None


def kind(data):
    """The kind of the scenario whose TOML dict is ``data`` (:func:`detect`), one of :data:`KINDS`;
    refused, naming the tables found, for a scenario no page covers."""
    k = detect(data)
    if k in PAGES:
        return k
    tables = ", ".join(sorted(k for k, v in data.items() if isinstance(v, (dict, list)))) or "none"
    found = f"{k} scenario (tables {tables})" if k else f"tables {tables}"
    raise InputError("scenario", found, f"a scenario of a kind the report covers ({', '.join(KINDS)}; "
                     "docs/report.md)")


def build(path, progress=None, **orders):
    """The report's page (:class:`axislab.report.page.Page`) and the scenario's report, for the scenario
    file ``path``; for a frequency-response CSV, the page of its fit with the structure ``orders``
    (``real_poles``, ``complex_poles``, ``real_zeros``, ``complex_zeros``, ``integrators``, ``delay``: the
    keywords of :func:`axislab.identify.identify_report`)."""
    page, report, _ = _build(path, _load(path), progress, orders)
    return page, report


def _build(path, data, progress, orders):
    """:func:`build` of the scenario ``path`` whose TOML dict is ``data`` (None for a CSV), and the kind."""
    import importlib

    from axislab import __version__
    from axislab.report.page import Page

    k = _kind(data, orders)
    module = importlib.import_module(f"axislab.report.{PAGES[k]}")
    if k in REPORTS:
        name, function = REPORTS[k].split(":")
        report = getattr(importlib.import_module(name), function)(path)
    else:
        report = module.run(path, k, progress, **(orders if k == "identify" else {}))
    what = "a frequency response" if data is None else f"{k} scenario"
    page = Page(report.title, f"axislab {__version__} report of {os.path.basename(str(path))} ({what})")
    module.sections(page, report, progress=progress)
    return page, report, k


def _kind(data, orders):
    """The page's kind: ``identify`` for a CSV (``data`` None), else :func:`kind`; a fit's structure is
    refused for a scenario, which has none to fit."""
    if data is None:
        return "identify"
    given = [k for k, v in orders.items() if v not in (None, False)]
    if given:
        from axislab.identify import ORDER_FLAGS

        flag = ORDER_FLAGS.get(given[0], "--" + given[0].replace("_", "-"))
        raise InputError(flag, orders[given[0]], "no fit structure for a scenario: the fit's options go with a "
                         "frequency-response CSV (axislab report DATA.csv --real-poles N ...)")
    return kind(data)


@dataclasses.dataclass(eq=False)
class PageFile(Result):
    """The page written: ``file``, the scenario's ``kind``, its ``runs`` and ``failed`` (runs that are not
    ok: they are on the page, with their status), the ``figure_count`` drawn, ``size_bytes`` and ``seconds``
    it took (running the scenario and drawing the page); ``source`` is the scenario's own report, whose
    PNG figures ``--out DIR`` writes beside the page."""

    file: str
    kind: str
    runs: int
    failed: int
    figure_count: int
    size_bytes: int
    seconds: float
    source: object = dataclasses.field(default=None, repr=False)

    @property
    def name(self):
        """``report`` (the result's name in file names)."""
        return "report"

    def to_dict(self):
        """Keys: ``file``, ``kind``, ``runs``, ``failed_runs``, ``figures``, ``size_bytes``, ``time_s``."""
        return {"file": self.file, "kind": self.kind, "runs": self.runs, "failed_runs": self.failed,
                "figures": self.figure_count, "size_bytes": self.size_bytes, "time_s": self.seconds}

    def figures(self):
        """The static figures of the scenario's own report (``axislab report ... --out DIR`` writes them as
        the scenario's command's ``--out`` does: the PNGs for papers), drawn now."""
        return self.source.figures() if self.source is not None else {}

    def table(self):
        """One line: what was written, its size, and how long it took."""
        return (f"wrote {self.file}: {self.size_bytes / 1e6:.1f} MB, {self.figure_count} figures of {self.runs} run{'s' * (self.runs != 1)} "
                f"({self.failed} not ok) in {self.seconds:.1f} s; open it in a browser, it needs no network")


def write(path, out, progress=None, **orders):
    """Write the report of the scenario (or frequency-response CSV) ``path`` to ``out`` (whole or not at
    all: a temporary file is renamed into place); ``orders`` as for :func:`build`; returns ``(PageFile, the
    scenario's report)``."""
    import time

    t0 = time.perf_counter()
    data = _load(path)
    page, report, k = _build(path, data, progress, orders)
    text = page.html()
    tmp = f"{out}.tmp-{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    runs, failed = _counts(report)
    done = PageFile(str(out), k, runs, failed, page.figures, os.path.getsize(out),
                    time.perf_counter() - t0, source=report)
    return done, report


def _counts(report):
    """``(runs, runs not ok)`` of a report: a sweep's rows (point × controller), else its results."""
    runs = failed = 0
    for r in report.results:
        st = r.row_status() if hasattr(r, "row_status") else [r.status]
        runs += len(st)
        failed += sum(s != "ok" for s in st)
    return runs, int(failed)


def _load(path):
    """The scenario's TOML dict, or None for a ``.csv`` file (a frequency response to fit)."""
    from axislab.scenario import load

    if str(path).lower().endswith(".csv"):
        return None
    return load(path)
