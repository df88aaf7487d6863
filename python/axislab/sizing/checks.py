"""The checks an engineer makes for a motor, a ratio and a move, vectorised over motors and ratios.

Source: ``Pasch (1984)`` ch. 2: eq 10 (torque with static and viscous loads), eq 1 at the
chosen ratio, eq 19 (``I = T/k``, dissipation ``I²R``), Fig 9 (the bang-coast-bang move). For every
motor ``i`` and ratio ``r[i, k]`` (with transmission inertia ``J_s[k]``):

- ``J = J_m + J_load + J_s``, ``J_eff = J/r + M r`` (eq 1), losses ``L0 = tau + F r`` and
  ``c = b/r + B r`` (eq 10), so the torque along the move is ``T = L0 + c v ± J_eff a``;
- peak torque: the largest ``|T|`` of the profile against the peak torque available up to the
  profile's top motor speed (:meth:`Motor.peak_torque_at`);
- RMS torque over the cycle (move + dwell; ``T`` is linear in ``t`` on each ramp, so
  ``∫ (A + B s/t_a)² ds = t_a (A² + A B + B²/3)``, exact) against the continuous torque;
- motor speed ``v_peak / r`` against ``w_max``;
- inertia ratio ``(M r² + J_load + J_s) / J_m`` against :attr:`Limits.max_inertia_ratio`;
- mean ohmic dissipation ``R T_rms² / k²`` (eq 19 averaged over the cycle), against
  :attr:`Limits.max_dissipation` if set;
- in time mode, the fastest move time against the specified time.

Which profile is checked: in acceleration mode the specified one. In time mode the trapezoid that makes
the move in exactly the specified time with the least RMS torque among ramp fractions 2 %, 3 %, ... 50 %
of the time (the 1/3-1/3-1/3 profile for a pure inertia) that the motor can drive at that ratio; if none
can but the fastest move fits, the fastest move followed by a rest.

The fastest move at a ratio (time mode) accelerates at the constant rate the motor sustains up to the
move's peak speed (eq 10 at that speed) with the torque available up to ``w_max``: for viscous loads
the triangular case solves ``J_eff a + c sqrt(a d) = T - L0`` for ``sqrt(a)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Check", "Evaluation", "evaluate"]

RAMP_FRACTIONS = np.arange(2, 51) / 100.0
_TOL = 1e-9


@dataclass(frozen=True)
class Check:
    """One check: what is needed, what is allowed, and whether it passes.

    Attributes
    ----------
    name : str
        ``peak_torque``, ``rms_torque``, ``speed``, ``inertia_ratio``, ``dissipation`` or ``move_time``.
    required : float
        What the move needs (N·m, rad/s, ratio, W or s).
    limit : float or None
        What the motor or the limits allow; ``None`` if the figure is not known.
    unit : str
        Unit of ``required`` and ``limit``.
    passed : bool or None
        ``None`` when not checked (limit unknown).

    Examples
    --------
    >>> ch = Check("speed", 500.0, 628.3, "rad/s", True)
    >>> round(ch.use, 3), round(ch.margin, 3)
    (0.796, 0.204)
    """

    name: str
    required: float
    limit: float | None
    unit: str
    passed: bool | None

    @property
    def use(self):
        """``required / limit``, or ``None``."""
        if self.limit is None:
            return None
        return self.required / self.limit if self.limit > 0 else float("inf")

    @property
    def margin(self):
        """``1 - use``: the fraction of the limit left (negative when failing), or ``None``."""
        u = self.use
        return None if u is None else 1.0 - u


def available_torque(motors, peak, curved, w):
    """Peak torque available up to motor speed ``w[i, k]``: constant, or from motor ``i``'s curve."""
    w = np.asarray(w, dtype=float)
    T = np.array(np.broadcast_to(peak[:, None], w.shape), dtype=float)
    for i in np.flatnonzero(curved):
        T[i] = motors[i].peak_torque_at(w[i])
    return T


def profile_loads(L0, c, Jeff, a, vp, ta, tc):
    """Peak ``|T|`` and ``∫ T² dt`` over one symmetric trapezoidal move (T linear on each piece)."""
    inertial = Jeff * a
    cv = c * vp
    A1, B1 = L0 + inertial, cv            # accelerating: from L0 + J_eff a to L0 + c v + J_eff a
    A2, B2 = L0 + cv - inertial, -cv      # decelerating: back down to L0 - J_eff a
    Tc = L0 + cv
    peak = np.maximum.reduce([np.abs(A1), np.abs(A1 + B1), np.abs(Tc), np.abs(A2), np.abs(A2 + B2)])
    sq = ta * (A1 * A1 + A1 * B1 + B1 * B1 / 3) + ta * (A2 * A2 + A2 * B2 + B2 * B2 / 3) + tc * Tc * Tc
    return peak, sq


@dataclass
class Evaluation:
    """Every figure of :func:`evaluate`, as arrays shaped like ``r`` (motors × options)."""

    r: np.ndarray
    J: np.ndarray
    r_prime: np.ndarray
    acceleration: np.ndarray      # achievable: eq 10 at the spec speed, or of the fastest move
    move_time: np.ndarray         # achievable move time
    profile_acceleration: np.ndarray
    profile_speed: np.ndarray
    profile_accel_time: np.ndarray
    profile_cruise_time: np.ndarray
    cycle_time: np.ndarray
    peak_torque: np.ndarray       # required
    available_torque: np.ndarray
    rms_torque: np.ndarray
    motor_speed: np.ndarray
    inertia_ratio: np.ndarray
    dissipation: np.ndarray
    speed_ok: np.ndarray
    objective: np.ndarray         # larger is better
    passes: dict                  # name -> bool array (NaN-limit checks pass)
    all_pass: np.ndarray


class Context:
    """A catalogue (as arrays) and a spec, ready to be evaluated at any ratios."""

    def __init__(self, motors, arrays, spec):
        self.motors, self.spec = motors, spec
        col = lambda k: arrays[k][:, None]  # noqa: E731
        self.Tpk, self.Tcont, self.Jm = arrays["peak_torque"], col("continuous_torque"), col("rotor_inertia")
        self.wmax, self.k, self.R = col("max_speed"), col("torque_constant"), col("resistance")
        self.curved = arrays["curved"]
        ld = spec.load
        self.M, self.Jload = ld.mass, ld.motor_side_inertia
        self.tau, self.b, self.F, self.B = ld.static_torque, ld.viscous_torque, ld.force, ld.damping
        self.move = spec.move
        if self.move.mode == "acceleration":
            self.prof = self.move.profile()

    def torque_at(self, w):
        return available_torque(self.motors, self.Tpk, self.curved, w)

    def geometry(self, r, Js):
        J = self.Jm + self.Jload + Js
        return J, J / r + self.M * r, self.tau + self.F * r, self.b / r + self.B * r

    def fastest(self, r, Js):
        """Time mode: acceleration, peak speed, time of the fastest move at ``r`` (module docstring)."""
        d = self.move.distance
        J, Jeff, L0, c = self.geometry(r, Js)
        vlim = r * self.wmax
        T0 = self.torque_at(np.broadcast_to(self.wmax, r.shape)) - L0
        with np.errstate(divide="ignore", invalid="ignore"):
            a_top = (T0 - c * vlim) / Jeff
            trap = (a_top > 0) & (vlim * vlim <= a_top * d)
            s = (-c * np.sqrt(d) + np.sqrt(c * c * d + 4 * Jeff * np.maximum(T0, 0))) / (2 * Jeff)
            a = np.where(trap, a_top, s * s)
            vp = np.where(trap, vlim, s * np.sqrt(d))
            t = np.where(trap, vlim / a_top + d / vlim, 2 * np.sqrt(d) / s)
        bad = T0 <= 0
        return np.where(bad, 0.0, a), np.where(bad, 0.0, vp), np.where(bad, np.inf, t)

    def acceleration_at_spec(self, r, Js):
        """Acceleration mode: eq 10's acceleration at the profile's peak speed, with the torque there."""
        J, Jeff, L0, c = self.geometry(r, Js)
        vp = self.prof.peak_speed
        return (self.torque_at(vp / r) - L0 - c * vp) / Jeff

    def objective(self, r, Js):
        """What the best ratio maximises: the acceleration, or minus the fastest move time."""
        if self.move.mode == "acceleration":
            return self.acceleration_at_spec(r, Js)
        return -self.fastest(r, Js)[2]


def _time_mode_profile(ctx, r, Js, a_fast, v_fast, t_fast):
    """The least-RMS trapezoid of the specified time within the motor's limits (module docstring)."""
    d, ts = ctx.move.distance, ctx.move.time
    J, Jeff, L0, c = ctx.geometry(r, Js)
    shape = r.shape
    f = RAMP_FRACTIONS.reshape((1,) * len(shape) + (-1,))
    ta = f * ts
    v = d / (ts - ta)
    a = v / ta
    ex = lambda x: np.asarray(x)[..., None]  # noqa: E731
    peak, sq = profile_loads(ex(L0), ex(c), ex(Jeff), a, v, ta, ts - 2 * ta)
    Tav = ex(ctx.torque_at(np.broadcast_to(ctx.wmax, shape)))
    ok = (v <= ex(r * ctx.wmax) * (1 + _TOL)) & (peak <= Tav * (1 + _TOL))
    j = np.argmin(np.where(ok, sq, np.inf), axis=-1)
    any_ok = ok.any(axis=-1)
    pick = lambda x: np.take_along_axis(np.broadcast_to(x, ok.shape), j[..., None], -1)[..., 0]  # noqa: E731
    a_p = np.where(any_ok, pick(a), a_fast)
    v_p = np.where(any_ok, pick(v), v_fast)
    # The fastest move itself: ramps of v/a, a coast over what the ramps leave of d (0 if triangular).
    moving = (a_fast > 0) & (v_fast > 0)
    a1, v1 = np.where(moving, a_fast, 1.0), np.where(moving, v_fast, 1.0)
    ta_fast = np.where(moving, v1 / a1, 0.0)
    tc_fast = np.where(moving, np.maximum(d - v1 * v1 / a1, 0.0) / v1, 0.0)
    ta_p = np.where(any_ok, pick(ta), ta_fast)
    tc_p = np.where(any_ok, pick(ts - 2 * ta), tc_fast)
    return a_p, v_p, ta_p, tc_p


def evaluate(ctx, r, Js):
    """All the checks at ratios ``r`` (motors × options) with option inertias ``Js``.

    Returns
    -------
    Evaluation
    """
    r = np.asarray(r, dtype=float)
    r = np.broadcast_to(r, (len(ctx.Tpk), r.shape[-1] if r.ndim else 1))
    Js = np.broadcast_to(np.asarray(Js, dtype=float), r.shape)
    J, Jeff, L0, c = ctx.geometry(r, Js)
    mv, lim = ctx.move, ctx.spec.limits
    d = mv.distance
    with np.errstate(divide="ignore", invalid="ignore"):
        if mv.mode == "acceleration":
            p = ctx.prof
            a_ach = ctx.acceleration_at_spec(r, Js)
            vcap = np.minimum(mv.speed, r * ctx.wmax)
            pos = a_ach > 0
            aa = np.where(pos, a_ach, 1.0)
            tri = vcap * vcap > aa * d
            t_ach = np.where(pos, np.where(tri, 2 * np.sqrt(d / aa), vcap / aa + d / vcap), np.inf)
            a_p = np.full(r.shape, p.acceleration)
            v_p = np.full(r.shape, p.peak_speed)
            ta_p = np.full(r.shape, p.accel_time)
            tc_p = np.full(r.shape, p.cruise_time)
            slot = np.full(r.shape, p.move_time)
            objective = a_ach
        else:
            a_ach, v_fast, t_ach = ctx.fastest(r, Js)
            a_p, v_p, ta_p, tc_p = _time_mode_profile(ctx, r, Js, a_ach, v_fast, t_ach)
            slot = np.maximum(mv.time, t_ach)
            objective = -t_ach
        cycle = mv.cycle_time(slot)
        peak, sq = profile_loads(L0, c, Jeff, a_p, v_p, ta_p, tc_p)
        rms = np.sqrt(sq / cycle)
        w_p = v_p / r
        Tav = ctx.torque_at(w_p)
        ir = (ctx.M * r * r + ctx.Jload + Js) / ctx.Jm
        diss = ctx.R * rms * rms / (ctx.k * ctx.k)
    speed_ok = w_p <= ctx.wmax * (1 + _TOL)
    passes = {
        "peak_torque": peak <= Tav * (1 + _TOL),
        "rms_torque": ~(rms > ctx.Tcont * (1 + _TOL)),    # NaN limit (unknown) passes
        "speed": speed_ok,
        "inertia_ratio": ir <= lim.max_inertia_ratio * (1 + _TOL),
        "dissipation": (np.ones(r.shape, bool) if lim.max_dissipation is None
                        else ~(diss > lim.max_dissipation * (1 + _TOL))),
    }
    if mv.mode == "time":
        passes["move_time"] = t_ach <= mv.time * (1 + _TOL)
    all_pass = np.logical_and.reduce(list(passes.values()))
    return Evaluation(r, J, np.sqrt(J / ctx.M), a_ach, t_ach, a_p, v_p, ta_p, tc_p, cycle, peak, Tav, rms, w_p,
                      ir, diss, speed_ok, objective, passes, all_pass)
