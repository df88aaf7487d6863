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
from axislab.sizing.catalogue import Catalogue, Motor
from axislab.sizing.checks import Check, Context, evaluate
from axislab.sizing.spec import G, MoveProfile, SizingSpec
from axislab.sizing.transmission import TransmissionOption

__all__ = ["MotorResult", "rank_motors", "check_motor"]

_UNITS = {"peak_torque": "N*m", "rms_torque": "N*m", "speed": "rad/s", "inertia_ratio": "",
          "dissipation": "W", "move_time": "s"}
_RPM = 60 / (2 * math.pi)


@dataclass(frozen=True)
class MotorResult:
    """One motor at its chosen ratio, with its checks.

    Attributes
    ----------
    rank : int
        1 for the best.
    motor : Motor
    option : TransmissionOption or None
        The chosen option (``None`` for a continuous ratio).
    ratio, r_prime, r_star : float
        Chosen ``r`` [m/rad], ``r' = sqrt(J/M)`` with every inertia at the motor, and ``r/r'``.
    a_star : float
        ``2/(r* + 1/r*)`` (eqs 3-5): acceleration kept against ``r'`` (for a pure inertia).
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

    Examples
    --------
    >>> from axislab.sizing import Motor, SizingSpec, Load, Move
    >>> res = check_motor(Motor("m", "", 10.0, 3.0, 1e-4, 600.0), SizingSpec(Load(10.0), Move(0.5, time=0.4)), 0.005)
    >>> res.feasible, res.mode, round(res.move_time, 4)
    (True, 'time', 0.1877)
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

    def summary(self):
        """A flat dict for tables and JSON (SI units unless the key says otherwise).

        Examples
        --------
        >>> from axislab.sizing import Motor, SizingSpec, Load, Move
        >>> spec = SizingSpec(Load(10.0), Move(0.5, time=0.4))
        >>> res = check_motor(Motor("m", "", 10.0, 3.0, 1e-4, 600.0), spec, 0.005)
        >>> s = res.summary()
        >>> s["motor"], s["feasible"], round(s["r_star"], 3)
        ('m', True, 1.581)
        """
        opt = self.option
        u = lambda n: self.check(n).use  # noqa: E731
        out = {
            "motor": self.motor.name, "family": self.motor.family, "rank": self.rank,
            "option": opt.label if opt else f"r = {self.ratio * 1e3:.4g} mm/rad",
            "ratio_m_per_rad": self.ratio,
            "lead_mm": self.ratio * 2 * math.pi * 1e3 if (opt is None or opt.kind == "ball_screw") else None,
            "r_prime_m_per_rad": self.r_prime, "r_star": self.r_star, "a_star": self.a_star,
            "acceleration_m_s2": self.acceleration, "acceleration_g": self.acceleration / G,
            "move_time_s": self.move_time, "cycle_time_s": self.cycle_time,
            "peak_torque_Nm": self.check("peak_torque").required, "peak_torque_use": u("peak_torque"),
            "rms_torque_Nm": self.check("rms_torque").required, "rms_torque_use": u("rms_torque"),
            "motor_speed_rpm": self.check("speed").required * _RPM, "speed_use": u("speed"),
            "inertia_ratio": self.check("inertia_ratio").required,
            "dissipation_W": self.check("dissipation").required,
            "profile": {"acceleration_m_s2": self.profile.acceleration, "peak_speed_m_s": self.profile.peak_speed,
                        "move_time_s": self.profile.move_time, "triangular": self.profile.triangular},
            "feasible": self.feasible, "reasons": list(self.reasons),
            "checks": [{"name": c.name, "required": c.required, "limit": c.limit, "unit": c.unit,
                        "passed": c.passed, "use": c.use} for c in self.checks],
        }
        return out


def _as_catalogue(catalogue):
    if isinstance(catalogue, Catalogue):
        return catalogue
    motors = list(catalogue)
    if not motors or not all(isinstance(m, Motor) for m in motors):
        raise InputError("catalogue", catalogue, "a Catalogue or a non-empty sequence of Motor")
    return Catalogue(motors)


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
    grid = np.log(lo) + (np.log(hi) - np.log(lo)) * np.linspace(0, 1, 33)[None, :]
    vals = np.nan_to_num(ctx.objective(np.exp(grid), 0.0), nan=-np.inf)
    i = np.argmax(vals, axis=1)
    left = np.take_along_axis(grid, np.maximum(i - 1, 0)[:, None], 1)
    right = np.take_along_axis(grid, np.minimum(i + 1, 32)[:, None], 1)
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


def _results(ctx, cat, picked, options, idx, spec):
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
        Best first (``rank`` 1).

    Examples
    --------
    >>> from axislab.sizing import load_catalogue, ball_screw_options, SizingSpec, Load, Move
    >>> spec = SizingSpec(Load(27.2), Move(0.5, acceleration=2.5 * 9.80665, speed=2.0, dwell=0.2))
    >>> best = rank_motors(load_catalogue(), spec, ball_screw_options([0.01, 0.02, 0.025, 0.04]))[0]
    >>> best.feasible, best.option.label
    (True, 'lead 40 mm')
    """
    if not isinstance(spec, SizingSpec):
        raise InputError("spec", spec, "a SizingSpec")
    cat = _as_catalogue(catalogue)
    ctx = Context(list(cat), cat.arrays(), spec)
    n = len(cat)
    if options is not None:
        options = list(options)
        if not options or not all(isinstance(o, TransmissionOption) for o in options):
            raise InputError("options", options, "a non-empty list of TransmissionOption")
        r = np.broadcast_to(np.array([[o.ratio for o in options]]), (n, len(options)))
        Js = np.array([[o.inertia for o in options]])
        ev = evaluate(ctx, r, Js)
        idx = _choose(ctx, ev)
    else:
        ev = evaluate(ctx, _optimal_ratios(ctx), 0.0)
        idx = np.zeros(n, dtype=int)
    return _results(ctx, cat, _pick(ev, idx), options, idx, spec)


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
    if not isinstance(spec, SizingSpec):
        raise InputError("spec", spec, "a SizingSpec")
    option = ratio if isinstance(ratio, TransmissionOption) else TransmissionOption(
        float(ratio), float(transmission_inertia), f"r = {float(ratio) * 1e3:.4g} mm/rad")
    if not (option.ratio > 0 and math.isfinite(option.ratio)):
        raise InputError("ratio", option.ratio, "a ratio > 0")
    return rank_motors(Catalogue([motor]), spec, [option])[0]
