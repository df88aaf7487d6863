"""Feed-hold controllers of the UBC controller: which criterion pulls the state line low, and how the
slave reference is formed (Seethaler 1993, sections 3.4, 4.1 and Table 4.1)."""

from dataclasses import dataclass, replace

from axislab import _validate as v
from axislab.exceptions import InputError

CRITERIA = ("none", "static", "absolute", "velocity_spline")
SPLINES = ("constant_acceleration", "constant_jerk")


@dataclass(frozen=True)
class Controller:
    """One way of running the machine.

    Parameters
    ----------
    name : str
        Label in tables and plots.
    criterion : {"none", "static", "absolute", "velocity_spline"}
        The simple servo (no state line); the static error of eq 4.1; the absolute allowed error of
        eq 3.12; the sign-sensitive velocity-spline criterion of eq 3.15.
    allowance : float
        Factor on each axis's theoretical ramp lag ``φss`` (eq 3.8) in the allowed error; the thesis's
        program recommends 1.25.
    delta_static : float
        ``δ_static`` [BLU] of eqs 3.10-3.15 and 4.1.
    feedforward : bool
        Add ``φss · v`` to the error (velocity feedforward, section 4.1.3), in the loop and the criterion.
    spline : {"constant_acceleration", "constant_jerk"}
        Position spline: eq 3.9, or the constant-jerk spline of appendix 2 whose clamped velocity
        (A2.11-A2.19) then serves as the expected velocity.
    velocity_average : int
        Master periods the velocity spline (eq 3.11) averages: 2, or 4 as section 4.2.1.3 suggests.
    compensate_mismatch : bool
        Shift the references of slower axes on a linear move so that every axis lags as the fastest
        (eqs 3.28-3.31).
    pid : tuple, optional
        ``(Kp, Ki, Kd, FF1, FF2)`` of a PID law with velocity and acceleration feedforward that replaces
        each axis's lead-lag filter (section 2.4; D/A counts per BLU, per BLU·s, ·s/BLU, ·s/BLU, ·s²/BLU).
    cross_coupling : tuple, optional
        ``(Kp, Ki, Kd, 0, 0)`` of the cross-coupled controller's PID on the contour error (section 2.6,
        eq 2.5), its output added along the path's normal.
    ccc_variable_gain : bool
        Use the cross-coupled controller's second-order (variable-gain) contour-error model,
        ``ε = n·e + κ (t·e)²/2``, exact to third order on a circle (Koren and Lo), instead of ``n·e``.
    prefilter : object, optional
        A reference prefilter (ZPETC eq 2.3, IKF eq 2.4): an object with ``apply(reference, velocity,
        machine) -> (reference, velocity)`` acting on the slave-rate reference of every axis (a
        non-causal filter has the whole reference: that is its preview).
    """

    name: str
    criterion: str = "none"
    allowance: float = 1.25
    delta_static: float = 0.0
    feedforward: bool = False
    spline: str = "constant_acceleration"
    velocity_average: int = 2
    compensate_mismatch: bool = False
    pid: tuple | None = None
    cross_coupling: tuple | None = None
    ccc_variable_gain: bool = False
    prefilter: object | None = None

    def __post_init__(self):
        if self.criterion not in CRITERIA:
            raise InputError(f"controller {self.name!r} criterion", self.criterion, "one of " + ", ".join(CRITERIA))
        if self.spline not in SPLINES:
            raise InputError(f"controller {self.name!r} spline", self.spline, "one of " + ", ".join(SPLINES))
        object.__setattr__(self, "allowance", v.positive(f"controller {self.name!r} allowance", self.allowance))
        object.__setattr__(self, "delta_static",
                           v.non_negative(f"controller {self.name!r} delta_static", self.delta_static))
        va = self.velocity_average
        if isinstance(va, bool) or not isinstance(va, int) or va < 2 or va % 2:
            raise InputError(f"controller {self.name!r} velocity_average", va, "an even whole number >= 2")
        for key in ("pid", "cross_coupling"):
            g = getattr(self, key)
            if g is not None:
                if len(g) != 5:
                    raise InputError(f"controller {self.name!r} {key}", g, "(Kp, Ki, Kd, FF1, FF2)")
                object.__setattr__(self, key, tuple(v.finite(f"controller {self.name!r} {key}", x) for x in g))
        for key in ("feedforward", "compensate_mismatch"):
            if not isinstance(getattr(self, key), bool):
                raise InputError(f"controller {self.name!r} {key}", getattr(self, key), "true or false")

    def with_options(self, **options):
        """A copy with some fields changed (unknown names raise ``TypeError``)."""
        return replace(self, **options)


#: The controllers of Table 4.1 and section 3.4.2, by key. The thesis does not give ``δ_static``; these
#: values are inferred from its published traverse times (docs/contour.md): the static criterion allows
#: only ``δ_static``, so the feed settles where ``φss v = δ_static``, and "a third of the original speed"
#: (0.68 s against 0.225 s) at 500 RPM gives ``δ ≈ 33 BLU`` at steady speed, and 40 BLU reproduces the
#: 0.68 s once the start and the corners are included; with the recommended allowance 1.25 the
#: velocity spline takes the thesis's 0.285 s with ``δ = 10 BLU``.
PRESETS = {
    "simple_servo": Controller("simple servo", "none"),
    "static_error": Controller("static error criterion", "static", delta_static=40.0),
    "absolute_error": Controller("absolute error criterion", "absolute", delta_static=10.0),
    "velocity_spline": Controller("velocity spline", "velocity_spline", delta_static=10.0),
    "velocity_feedforward": Controller("velocity feedforward", "velocity_spline", delta_static=10.0, feedforward=True),
    "constant_jerk": Controller("constant jerk position spline", "velocity_spline", delta_static=10.0,
                              spline="constant_jerk"),
}


def preset(key, **options):
    """The preset controller ``key`` with optional field overrides.

    Examples
    --------
    >>> preset("velocity_spline", delta_static=2.0).delta_static
    2.0
    """
    if key not in PRESETS:
        raise InputError("controller kind", key, "one of " + ", ".join(PRESETS))
    return PRESETS[key].with_options(**options) if options else PRESETS[key]
