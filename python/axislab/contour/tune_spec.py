"""The ``[tune]`` table of a contour scenario: which keys the optimiser may change and over what range,
the path tolerance (and budgets) a setting must meet, and how many runs it may take (docs/sweep.md,
"Tuning").

The parameters use the key paths and range syntax of ``[sweep.parameters]`` (:mod:`sweep_spec`, so
that units are checked the same way), without ``steps``: the optimiser picks the values.
"""

import dataclasses

from axislab.contour import sweep_spec
from axislab.exceptions import ScenarioError
from axislab.scenario import Table
from axislab.units import to_si

#: The most runs one search (a controller, a path, a tolerance) may take: 10^5 runs of the 500 RPM
#: corner are about 20 s on one core (BENCHMARKS.md: 10^6 points in 171 s).
MAX_BUDGET = 10**5

#: What the optimiser may minimise: a run's figures that are smaller for a better setting.
TUNE_OBJECTIVES = ("traverse_time", "settle_time", "hold_time", "rms_path_error", "peak_current",
                   "saturated_time")


@dataclasses.dataclass(frozen=True)
class TuneSpec:
    """A parsed ``[tune]`` table; ``tolerance`` [BLU], ``peak_current`` [A] and ``max_time`` [s] (or None);
    ``tolerance_unit`` is how the file gave it (``"BLU"`` or ``"um"``) and ``blu_per_um`` the factor
    used for µm (None in BLU)."""

    parameters: tuple
    tolerance: float
    tolerance_unit: str
    blu_per_um: float | None
    peak_current: float | None
    max_time: float | None
    objective: str
    seed: int
    coarse: int
    budget: int
    controllers: tuple | None


def _retag(e):
    """A sweep_spec error named under ``tune.`` instead of ``sweep.``."""
    key = e.key.replace("sweep.", "tune.", 1) if isinstance(e.key, str) else e.key
    return ScenarioError(key, e.value, e.expected)


def _tolerance(t, scenario):
    """The tolerance [BLU] from BLU, or from a length where every axis gives its BLU per mm.

    With axes of different BLU/mm a path error of ``e`` BLU is at most ``e / min(k)`` mm whatever its
    direction, so ``min(k)`` converts a length tolerance into a BLU bound that guarantees it (exact when
    the axes agree, as on a machine with one BLU per mm)."""
    key, raw = t.key("tolerance"), t.raw("tolerance")
    k = [a.servo.blu_per_mm for a in scenario.machine.axes]
    try:
        x, unit, factor = to_si(key, raw, "BLU"), "BLU", None
    except ScenarioError:
        try:
            mm = to_si(key, raw, "mm")
        except ScenarioError:
            mm = None
        if mm is None or None in k:
            have = "" if None in k else ", µm or mm"
            raise ScenarioError(key, raw, f"a path error in BLU{have} (e.g. '20 BLU'"
                                + (")" if None in k else ", '20 um')") + ("; lengths need blu_per_mm (or screw_lead "
                                "with encoder_counts) on every [[axis]]" if None in k else "")) from None
        factor = min(k) / 1000.0
        x, unit = mm * 1000.0 * factor, "um"
    if not x > 0:
        raise ScenarioError(key, raw, "a path error > 0")
    return x, unit, factor


def parse_tune(raw, data, scenario):
    """The :class:`TuneSpec` of the ``[tune]`` table ``raw`` (``data``: the file's dict; ``scenario`` as
    parsed); every error names its key, the value and what was expected."""
    if not isinstance(raw, dict):
        raise ScenarioError("tune", raw, "a table")
    t = Table(raw, "tune")
    if not t.has("tolerance"):
        raise ScenarioError("tune.tolerance", "missing", "a path error such as '20 BLU' (or '20 um' on a machine in mm)")
    tolerance, unit, factor = _tolerance(t, scenario)
    peak = t.quantity("peak_current", "A", positive=True) if t.has("peak_current") else None
    max_time = t.quantity("max_time", "s", positive=True) if t.has("max_time") else None
    objective = t.string("objective", "traverse_time", choices=TUNE_OBJECTIVES)
    seed = t.integer("seed", 0)
    if seed < 0:
        raise ScenarioError("tune.seed", seed, "a whole number >= 0")
    budget = t.integer("budget", 2000)
    if not 1 <= budget <= MAX_BUDGET:
        raise ScenarioError("tune.budget", budget, f"a whole number of runs from 1 to {MAX_BUDGET} (10^5: the "
                            "tuner's limit, docs/sweep.md)")
    coarse = t.integer("coarse", min(64, budget))
    if not 5 <= coarse <= budget:
        raise ScenarioError("tune.coarse", coarse, f"a whole number of points from 5 to the budget ({budget}): the "
                            "coarse Sobol sweep is the optimiser's first population")
    ptab = t.raw("parameters")
    if not isinstance(ptab, dict) or not ptab:
        raise ScenarioError("tune.parameters", ptab, 'a table of key paths, e.g. "controller.delta_static" = '
                            '{from = "0 BLU", to = "80 BLU"}')
    params, taken = [], {}
    for key, value in ptab.items():
        if isinstance(value, dict) and "steps" in value:
            raise ScenarioError(f"tune.parameters.{key!r}.steps", value["steps"], "no steps: a range {from, to} "
                                "(the optimiser picks the values) or a list")
        try:
            names, punit, kind = sweep_spec._resolve(key, data, scenario)
            spec = sweep_spec._spec(key, value, punit, kind, "sobol")
        except ScenarioError as e:
            raise _retag(e) from None
        for n in names:
            if n in taken:
                raise ScenarioError(f"tune.parameters.{key!r}", key, f"a key other than {taken[n]!r} (both set {n})")
            taken[n] = key
        params.append(sweep_spec.Parameter(key, names, punit, kind, spec))
    controllers = sweep_spec.parse_controllers(t, scenario, "tune")
    t.done()
    return TuneSpec(tuple(params), tolerance, unit, factor, peak, max_time, objective, seed, coarse, budget,
                    controllers)
