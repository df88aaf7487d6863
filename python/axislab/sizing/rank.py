"""Rank a motor catalogue for an axis: each motor at its best ratio, checked, fastest first.

Source: ``Pasch (1984)`` ch. 2: Fig 3 ranks motors by the acceleration they give at the
optimal ratio (eq 6), Fig 12 by the time of a speed-limited move (eq 27). :func:`rank_motors` does
both for a whole catalogue at once with numpy, with the ratio chosen per motor:

- from discrete options (ball-screw leads, pulleys): the option that passes every check of
  :mod:`axislab.sizing.checks` and, among those (or among all if none passes), gives the highest
  acceleration (acceleration mode; options that cannot reach the speed come last, the largest ratio
  first) or the shortest move (time mode);
- continuous: the ratio that maximises the objective, by a log-spaced scan of 33 ratios followed by a
  golden-section search between the scan's neighbours (vectorised over motors). In acceleration mode
  the scan starts at the smallest ratio that reaches the specified speed, ``v / w_max``: the optimum
  clipped to the speed limit. Without losses this is eq 13's ``Γ r'`` (``r'`` when lossless) clipped,
  or in time mode eqs 22/25; ``tests/test_sizing.py`` checks both.

Motors are ordered feasible first, then by achievable acceleration (acceleration mode) or move time
(time mode), then by name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from axislab.exceptions import InputError
from axislab.results import Result
from axislab.sizing import _arrays as ca
from axislab.sizing.catalogue import Catalogue, Motor
from axislab.sizing.checks import RAMP_FRACTIONS, Check, Context, evaluate
from axislab.sizing.spec import G, MoveProfile, SizingSpec
from axislab.sizing.transmission import MAX_OPTIONS, TransmissionOption
from axislab.units import RPM

__all__ = ["MotorResult", "rank_motors", "check_motor"]

_UNITS = {"peak_torque": "N*m", "rms_torque": "N*m", "speed": "rad/s", "inertia_ratio": "",
          "dissipation": "W", "move_time": "s"}
_RPM = 1 / RPM                # rpm per rad/s
_SCAN = 33                    # log-spaced ratios of the continuous scan
#: Motors are evaluated in chunks of at most this many grid points (motors × options × ramp fractions):
#: a chunk's temporaries then take some tens of MB.
GRID_BUDGET = 500_000


@dataclass(frozen=True, eq=False)
class MotorResult(Result):
    """One motor at its chosen ratio, with its checks.

    Attributes
    ----------
    rank : int
        1 for the best.
    motor : Motor
    option : TransmissionOption or None
        The chosen option (``None`` for a continuous ratio).
    ratio, r_prime, r_star : float
        Chosen ``r`` [m/rad], ``r' = sqrt(J/M)`` with every inertia at the motor (Pasch 1984, eq 2),
        and ``r/r'`` (eq 3).
    a_star : float
        ``2/(r* + 1/r*)`` (Pasch 1984, eqs 3-5): acceleration kept against ``r'`` (for a pure inertia).
    acceleration : float
        Achievable acceleration at this ratio [m/s²] (eq 10 at the move's peak speed; in time mode the
        fastest move's).
    move_time : float
        Achievable move time [s]: with ``acceleration`` up to the specified speed (acceleration mode),
        or the fastest move (time mode).
    profile : MoveProfile
        The move the checks were made on.
    cycle_time : float
        Move slot plus dwell [s].
    checks : tuple of Check
    feasible : bool
        Every check passed.
    reasons : tuple of str
        Why not, if not.
    mode : str
        ``"acceleration"`` or ``"time"``.

    A motor that fails a check is a ranking outcome, not a failed run: its ``status`` is
    ``"infeasible"`` (``"ok"`` when feasible), and :func:`~axislab.sizing.size_report` is ok as long as
    one motor is feasible.

    Examples
    --------
    >>> from axislab.sizing import Motor, SizingSpec, Load, Move
    >>> res = check_motor(Motor("m", "", 10.0, 3.0, 1e-4, 600.0), SizingSpec(Load(10.0), Move(0.5, time=0.4)), 0.005)
    >>> res.status, res.mode, round(res.move_time, 4)
    ('ok', 'time', 0.1877)
    >>> d = res.to_dict()
    >>> d["motor"], round(d["r_star"], 3), round(d["speed_use_percent"], 1)
    ('m', 1.581, 62.2)
    """

    rank: int
    motor: Motor
    option: TransmissionOption | None
    ratio: float
    r_prime: float
    r_star: float
    a_star: float
    acceleration: float
    move_time: float
    profile: MoveProfile
    cycle_time: float
    checks: tuple
    feasible: bool
    reasons: tuple
    mode: str

    @property
    def name(self):
        """The motor's name (figure keys and file names)."""
        return self.motor.name

    @property
    def status(self):
        """``"ok"`` if every check passes, else ``"infeasible"`` (the reasons say why)."""
        return "ok" if self.feasible else "infeasible"

    def check(self, name):
        """The :class:`Check` called ``name``.

        Examples
        --------
        >>> from axislab.sizing import Motor, SizingSpec, Load, Move
        >>> spec = SizingSpec(Load(10.0), Move(0.5, time=0.4))
        >>> res = check_motor(Motor("m", "", 10.0, 3.0, 1e-4, 600.0), spec, 0.005)
        >>> res.check("speed").passed
        True
        """
        for c in self.checks:
            if c.name == name:
                return c
        raise KeyError(name)

    def _use_percent(self, name):
        u = self.check(name).use
        return None if u is None else 100.0 * u

    @property
    def option_label(self):
        """The chosen transmission as text: ``"lead 40 mm"``, or ``"r = 3.183 mm/rad"`` (continuous)."""
        return self.option.label if self.option else f"r = {self.ratio * 1e3:.4g} mm/rad"

    def to_dict(self):
        """The motor's ranking as a JSON-ready dict (unit suffixes of :data:`axislab.results.UNIT_SUFFIXES`).

        Keys: ``rank``, ``motor``, ``family``, ``status`` (``ok`` or ``infeasible``), ``mode``,
        ``option``, ``ratio_m_per_rad``, ``lead_mm`` (ball screws and continuous ratios, else ``None``),
        ``r_prime_m_per_rad``, ``r_star``, ``a_star``, ``acceleration_m_s2``, ``acceleration_g``,
        ``move_time_s``, ``cycle_time_s``, ``peak_torque_nm``, ``peak_torque_use_percent``,
        ``rms_torque_nm``, ``rms_torque_use_percent``, ``motor_speed_rpm``, ``speed_use_percent``,
        ``inertia_ratio``, ``dissipation_w``, ``profile`` (``acceleration_m_s2``, ``peak_speed_m_s``,
        ``accel_time_s``, ``cruise_time_s``, ``move_time_s``, ``triangular``), ``feasible``, ``reasons``
        and ``checks`` (``name``, ``required``, ``limit``, ``unit``, ``passed``, ``use_percent``). A use
        is required over available in percent; unknown values are ``None``.
        """
        opt = self.option
        p = self.profile
        return {
            "rank": self.rank, "motor": self.motor.name, "family": self.motor.family, "status": self.status,
            "mode": self.mode, "option": self.option_label,
            "ratio_m_per_rad": self.ratio,
            "lead_mm": self.ratio * 2 * math.pi * 1e3 if (opt is None or opt.kind == "ball_screw") else None,
            "r_prime_m_per_rad": self.r_prime, "r_star": self.r_star, "a_star": self.a_star,
            "acceleration_m_s2": self.acceleration, "acceleration_g": self.acceleration / G,
            "move_time_s": self.move_time, "cycle_time_s": self.cycle_time,
            "peak_torque_nm": self.check("peak_torque").required,
            "peak_torque_use_percent": self._use_percent("peak_torque"),
            "rms_torque_nm": self.check("rms_torque").required,
            "rms_torque_use_percent": self._use_percent("rms_torque"),
            "motor_speed_rpm": self.check("speed").required * _RPM, "speed_use_percent": self._use_percent("speed"),
            "inertia_ratio": self.check("inertia_ratio").required,
            "dissipation_w": self.check("dissipation").required,
            "profile": {"acceleration_m_s2": p.acceleration, "peak_speed_m_s": p.peak_speed,
                        "accel_time_s": p.accel_time, "cruise_time_s": p.cruise_time,
                        "move_time_s": p.move_time, "triangular": p.triangular},
            "feasible": self.feasible, "reasons": list(self.reasons),
            "checks": [{"name": c.name, "required": c.required, "limit": c.limit, "unit": c.unit,
                        "passed": c.passed, "use_percent": None if c.use is None else 100.0 * c.use}
                       for c in self.checks],
        }

    def table(self):
        """The motor as a one-row table (the columns of ``axislab size``), with its reasons if infeasible."""
        from axislab.sizing.motor_table import motor_table

        text = motor_table([self])
        return text if self.feasible else text + "\n  " + "; ".join(self.reasons)


def _as_catalogue(catalogue):
    if not isinstance(catalogue, Catalogue):
        if isinstance(catalogue, (str, bytes)) or not hasattr(catalogue, "__iter__"):
            raise TypeError(f"catalogue must be a Catalogue or a sequence of Motor, not {type(catalogue).__name__}")
        catalogue = Catalogue(list(catalogue))
    if not len(catalogue):
        raise InputError("catalogue", "no motors", "a Catalogue or a non-empty sequence of Motor")
    return catalogue


def _golden_max(f, lo, hi, iters=60):
    """Maximise ``f`` (vectorised) on ``[lo, hi]`` elementwise by golden-section search."""
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iters):
        left = fc >= fd                      # the maximum is in [a, d]
        a2, b2 = np.where(left, a, c), np.where(left, d, b)
        x = np.where(left, b2 - g * (b2 - a2), a2 + g * (b2 - a2))
        fx = f(x)
        c, fc, d, fd = (np.where(left, x, d), np.where(left, fx, fd), np.where(left, c, x),
                        np.where(left, fc, fx))
        a, b = a2, b2
    return (a + b) / 2


def _optimal_ratios(ctx):
    """The continuous best ratio of every motor (module docstring), shape (N, 1)."""
    J0 = ctx.Jm + ctx.Jload
    rp = np.sqrt(J0 / ctx.M)
    if ctx.move.mode == "acceleration":
        lo = np.maximum(rp / 30, ctx.prof.peak_speed / ctx.wmax)
        hi = np.maximum(30 * rp, lo * (1 + 1e-9))
    else:
        Tpk = ctx.Tpk[:, None]
        d_star = ctx.move.distance * Tpk * math.sqrt(ctx.M) / (2 * ctx.wmax ** 2 * J0 ** 1.5)
        lo, hi = rp / 30, 30 * rp * np.maximum(1.0, np.cbrt(d_star))
    f = lambda x: ctx.objective(np.exp(x), 0.0)  # noqa: E731
    grid = np.log(lo) + (np.log(hi) - np.log(lo)) * np.linspace(0, 1, _SCAN)[None, :]
    vals = np.nan_to_num(ctx.objective(np.exp(grid), 0.0), nan=-np.inf)
    i = np.argmax(vals, axis=1)
    left = np.take_along_axis(grid, np.maximum(i - 1, 0)[:, None], 1)
    right = np.take_along_axis(grid, np.minimum(i + 1, _SCAN - 1)[:, None], 1)
    x = _golden_max(lambda z: np.nan_to_num(f(z), nan=-np.inf), left, right)
    best_grid = np.take_along_axis(grid, i[:, None], 1)
    # Keep the scan's point if the search somehow ended lower (a plateau of -inf, say).
    x = np.where(f(x) >= f(best_grid), x, best_grid)
    return np.exp(x)


def _choose(ctx, ev):
    """Index of the best option per motor (module docstring)."""
    if ctx.move.mode == "acceleration":
        level = 2 * ev.all_pass + ev.speed_ok
        secondary = np.where(ev.speed_ok, ev.objective, ev.r)
    else:
        level = ev.all_pass.astype(int)
        secondary = ev.objective
    best = level.max(axis=1, keepdims=True)
    return np.argmax(np.where(level == best, np.nan_to_num(secondary, nan=-np.inf), -np.inf), axis=1)


def _pick(ev, j):
    """``ev`` with every array reduced to column ``j[i]`` of row ``i``."""
    out = {}
    for k, x in vars(ev).items():
        if isinstance(x, dict):
            out[k] = {n: np.take_along_axis(np.broadcast_to(y, ev.r.shape), j[:, None], 1)[:, 0]
                      for n, y in x.items()}
        else:
            out[k] = np.take_along_axis(np.broadcast_to(x, ev.r.shape), j[:, None], 1)[:, 0]
    return out


def _reason(c):
    if c.name == "peak_torque":
        return f"peak torque {c.required:.3g} N·m > {c.limit:.3g} N·m available"
    if c.name == "rms_torque":
        return f"RMS torque {c.required:.3g} N·m > continuous {c.limit:.3g} N·m"
    if c.name == "speed":
        return f"motor speed {c.required * _RPM:.0f} rpm > {c.limit * _RPM:.0f} rpm"
    if c.name == "inertia_ratio":
        return f"inertia ratio {c.required:.3g} > {c.limit:g}"
    if c.name == "dissipation":
        return f"dissipation {c.required:.3g} W > {c.limit:g} W"
    return f"fastest move {c.required:.4g} s > {c.limit:.4g} s"


def _results(cat, picked, options, idx, spec):
    lim, mv = spec.limits, spec.move
    n = len(cat)
    order_obj = np.nan_to_num(picked["objective"], nan=-np.inf)
    feasible = picked["all_pass"]
    order = np.lexsort((np.array([m.name for m in cat]), -order_obj, ~feasible))
    results = []
    for rank, i in enumerate(order, start=1):
        m = cat[i]
        g = {k: (float(v[i]) if not isinstance(v, dict) else None) for k, v in picked.items()}
        passes = {k: bool(v[i]) for k, v in picked["passes"].items()}
        limits = {"peak_torque": g["available_torque"], "rms_torque": m.continuous_torque,
                  "speed": m.max_speed, "inertia_ratio": lim.max_inertia_ratio,
                  "dissipation": lim.max_dissipation}
        required = {"peak_torque": g["peak_torque"], "rms_torque": g["rms_torque"], "speed": g["motor_speed"],
                    "inertia_ratio": g["inertia_ratio"], "dissipation": g["dissipation"]}
        if mv.mode == "time":
            limits["move_time"], required["move_time"] = mv.time, g["move_time"]
        checks = []
        for name in required:
            req, li = required[name], limits[name]
            known = li is not None and not (name == "dissipation" and not math.isfinite(req))
            checks.append(Check(name, None if not math.isfinite(req) and name == "dissipation" else req,
                                li if known else None, _UNITS[name], passes[name] if known else None))
        reasons = [_reason(c) for c in checks if c.passed is False]
        if g["acceleration"] <= 0:
            reasons.insert(0, "the static and viscous loads take all the peak torque")
        ta, tc = g["profile_accel_time"], g["profile_cruise_time"]
        prof = MoveProfile(mv.distance, g["profile_acceleration"], g["profile_speed"], ta, tc,
                           tc <= 0 and (mv.speed is None or g["profile_speed"] < mv.speed * (1 - 1e-12)))
        rs = g["r"] / g["r_prime"]
        opt = None if options is None else options[int(idx[i])]
        results.append(MotorResult(rank, m, opt, g["r"], g["r_prime"], rs, 2 / (rs + 1 / rs),
                                   g["acceleration"], g["move_time"], prof, g["cycle_time"], tuple(checks),
                                   bool(feasible[i]) and g["acceleration"] > 0, tuple(reasons), mv.mode))
    assert len(results) == n
    return results


def rank_motors(catalogue, spec, options=None):
    """Every motor of ``catalogue`` at its best ratio for ``spec``, checked and ranked.

    Parameters
    ----------
    catalogue : Catalogue or sequence of Motor
        E.g. :func:`~axislab.sizing.load_catalogue`.
    spec : SizingSpec
        Load, move and limits.
    options : sequence of TransmissionOption, optional
        Available transmissions (:func:`~axislab.sizing.ball_screw_options`, ...). ``None``: any ratio.

    Returns
    -------
    list of MotorResult
        Best first (``rank`` 1); an infeasible motor has ``status == "infeasible"`` and its reasons.

    Raises
    ------
    InputError
        An empty catalogue or option list, more than ``MAX_OPTIONS`` options, or figures whose
        combination overflows double precision (each figure alone is checked by the model objects).
    TypeError
        A ``spec`` that is not a SizingSpec, or options that are not TransmissionOption.

    Notes
    -----
    The motors are evaluated in chunks of at most :data:`GRID_BUDGET` grid points (motors × options,
    × the 49 ramp fractions in time mode), so memory stays bounded whatever the catalogue's size.

    Examples
    --------
    >>> from axislab.sizing import load_catalogue, ball_screw_options, SizingSpec, Load, Move
    >>> spec = SizingSpec(Load(27.2), Move(0.5, acceleration=2.5 * 9.80665, speed=2.0, dwell=0.2))
    >>> best = rank_motors(load_catalogue(), spec, ball_screw_options([0.01, 0.02, 0.025, 0.04]))[0]
    >>> best.feasible, best.option.label
    (True, 'lead 40 mm')
    """
    if not isinstance(spec, SizingSpec):
        raise TypeError(f"spec must be a SizingSpec, not {type(spec).__name__}")
    cat = _as_catalogue(catalogue)
    if options is not None:
        if isinstance(options, (str, bytes, TransmissionOption)) or not hasattr(options, "__iter__"):
            raise TypeError(f"options must be a list of TransmissionOption, not {type(options).__name__}")
        options = list(options)
        if not options:
            raise InputError("options", options, "a non-empty list of TransmissionOption (or None: any ratio)")
        if len(options) > MAX_OPTIONS:
            raise InputError("options", f"{len(options):,} options", f"at most {MAX_OPTIONS:,} options")
        for i, o in enumerate(options):
            if not isinstance(o, TransmissionOption):
                raise TypeError(f"options[{i}] must be a TransmissionOption, not {type(o).__name__}")
    # Evaluate a chunk of motors at a time, so that memory stays bounded whatever the catalogue's size.
    per_motor = max(_SCAN, len(options) if options else 1) * (len(RAMP_FRACTIONS) if spec.move.mode == "time" else 1)
    chunk = max(1, GRID_BUDGET // per_motor)
    arrays = cat.arrays()
    picked, idx = [], []
    try:
        with np.errstate(over="raise"):
            for a in range(0, len(cat), chunk):
                b = min(a + chunk, len(cat))
                ctx = Context(list(cat.motors[a:b]), {k: v[a:b] for k, v in arrays.items()}, spec)
                p, j = _evaluate_chunk(ctx, options)
                picked.append(p)
                idx.append(j)
    except FloatingPointError as e:
        # Each figure is within the domain (axislab.sizing._arrays), but their combination is not.
        raise InputError("spec", "the load, the move and the motors' figures together",
                         f"figures whose products stay within double precision (the checks overflowed: {e})") from None
    merged = {k: ({n: np.concatenate([p[k][n] for p in picked]) for n in picked[0][k]} if isinstance(picked[0][k], dict)
                  else np.concatenate([p[k] for p in picked])) for k in picked[0]}
    return _results(cat, merged, options, np.concatenate(idx), spec)


def _evaluate_chunk(ctx, options):
    """The picked figures and the chosen option's index of every motor of ``ctx``."""
    n = len(ctx.motors)
    if options is not None:
        r = np.broadcast_to(np.array([[o.ratio for o in options]]), (n, len(options)))
        Js = np.array([[o.inertia for o in options]])
        ev = evaluate(ctx, r, Js)
        idx = _choose(ctx, ev)
    else:
        ev = evaluate(ctx, _optimal_ratios(ctx), 0.0)
        idx = np.zeros(n, dtype=int)
    return _pick(ev, idx), idx


def check_motor(motor, spec, ratio, *, transmission_inertia=0.0):
    """The checks for one motor at one given ratio (no choice of ratio).

    Parameters
    ----------
    motor : Motor
    spec : SizingSpec
    ratio : float or TransmissionOption
        ``r`` [m/rad], or an option (its inertia then counts).
    transmission_inertia : float, optional
        ``J_s`` [kg·m²] when ``ratio`` is a number.

    Returns
    -------
    MotorResult

    Examples
    --------
    >>> import math
    >>> from axislab.sizing import load_catalogue, SizingSpec, Load, Move
    >>> m = next(m for m in load_catalogue() if m.name == "Yaskawa SGM7A-15A")
    >>> res = check_motor(m, SizingSpec(Load(27.2), Move(0.5, acceleration=24.5, speed=2.0)), 0.02 / (2 * math.pi))
    >>> res.feasible, round(res.check("peak_torque").required, 2)
    (True, 3.66)
    """
    if not isinstance(motor, Motor):
        raise TypeError(f"motor must be a Motor, not {type(motor).__name__}")
    if not isinstance(spec, SizingSpec):
        raise TypeError(f"spec must be a SizingSpec, not {type(spec).__name__}")
    if isinstance(ratio, TransmissionOption):
        option = ratio
    else:
        r = ca.positive_number("ratio", ratio)
        option = TransmissionOption(r, ca.non_negative_number("transmission_inertia", transmission_inertia),
                                    f"r = {r * 1e3:.4g} mm/rad")
    return rank_motors(Catalogue([motor]), spec, [option])[0]
