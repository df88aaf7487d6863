"""The published tables a contour or compare scenario can reproduce, with why axislab's numbers differ.

A scenario names the table it reproduces with a top-level ``seed = "Seethaler 1993, Table 4.1"``
(docs/scenario.md); the report (docs/report.md) then puts the seed's numbers beside axislab's, row by
row, each with the reason for the difference that docs/contour.md and docs/compare.md work out. A row
is matched by the controller's kind (and, where the table has several, the path's name)."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class SeedRow:
    """One published number: ``value`` of ``quantity`` (a key of a run's ``to_dict()``, e.g.
    ``max_path_error_blu``) for a controller of ``kind`` (on the path named ``path``, or on every path
    when None), and ``why`` axislab's differs, citing the docs that show it."""

    kind: str
    quantity: str
    value: float
    why: str
    path: str | None = None


@dataclasses.dataclass(frozen=True)
class SeedTable:
    """A seed's table: its ``name`` (the scenario's ``seed``), what it is (``title``), its ``rows`` and the
    page of the docs that compares it (``docs``)."""

    name: str
    title: str
    rows: tuple
    docs: str

    def matches(self, kind, path):
        """The rows of this table for a controller of ``kind`` on the path named ``path``.

        Examples
        --------
        >>> [r.quantity for r in TABLE_4_1.matches("velocity_spline", "corner 500 rpm")]
        ['traverse_time_s', 'max_path_error_blu']
        """
        return [r for r in self.rows if r.kind == kind and (r.path is None or r.path == path)]


#: Why the corner errors of the state line do not reproduce (docs/contour.md, "Table 4.1, corner at 500 RPM").
_HELD = ("not reproduced by any constants at this speed: when the line goes low the free axis's reference "
         "stops dead, but that axis needs v²/(2α_max) = 283 BLU to stop and lags only φss v = 100 BLU, so it "
         "overshoots its frozen reference; over δ 0-20 BLU × allowance 1.0-1.5 no run gave under 35 BLU "
         "(docs/contour.md)")

TABLE_4_1 = SeedTable(
    "Seethaler 1993, Table 4.1", "Seethaler (1993) Table 4.1: the simulated corner at 500 RPM",
    (
        SeedRow("simple_servo", "traverse_time_s", 0.2250, "reproduces to 1 ms"),
        SeedRow("simple_servo", "max_path_error_blu", 260.0,
                "the thesis read 260 BLU at the first corner (Fig 4.6's window), where axislab gives 244 BLU; "
                "the whole run's largest error is at the second corner, which the reversing axis reaches still "
                "lagging from the first (docs/contour.md)"),
        SeedRow("static_error", "traverse_time_s", 0.6800,
                "the thesis gives no δ_static: 40 BLU is inferred from this time (docs/contour.md, assumptions)"),
        SeedRow("static_error", "max_path_error_blu", 7.0, "reproduces: the most accurate and the slowest"),
        SeedRow("velocity_spline", "traverse_time_s", 0.2850, "reproduces with δ = 10 BLU (docs/contour.md)"),
        SeedRow("velocity_spline", "max_path_error_blu", 5.0, _HELD),
        SeedRow("velocity_feedforward", "traverse_time_s", 0.2875,
                "δ = 10 BLU as for the velocity spline (the thesis gives none); the ordering reproduces"),
        SeedRow("velocity_feedforward", "max_path_error_blu", 45.0,
                "worse than the velocity spline, as the thesis concludes, and larger than 45 BLU for the velocity "
                "spline's reason: the free axis overshoots its frozen reference at the corner (docs/contour.md)"),
        SeedRow("constant_jerk", "traverse_time_s", 0.2795, "δ = 10 BLU as for the velocity spline"),
        SeedRow("constant_jerk", "max_path_error_blu", 5.0, _HELD),
    ),
    "docs/contour.md, \"Table 4.1, corner at 500 RPM, beside the thesis\" and \"Which measure gives Table 4.1's "
    "errors?\"")

#: Table 4.7's numbers come from different experiments (docs/compare.md).
_OTHER_EXPERIMENT = ("the thesis's number is from a simulation at 25 RPM, twenty times slower than this corner; "
                     "Table 4.7 gathers numbers from different experiments (docs/compare.md)")

TABLE_4_7 = SeedTable(
    "Seethaler 1993, Table 4.7", "Seethaler (1993) Table 4.7: the performance factor η = v / max error (eq 4.9)",
    (
        SeedRow("zpetc", "eta_per_s", 375.0, _OTHER_EXPERIMENT, path="corner 500 rpm"),
        SeedRow("ccc", "eta_per_s", 750.0, _OTHER_EXPERIMENT, path="corner 500 rpm"),
        SeedRow("velocity_spline", "eta_per_s", 1500.0,
                "the thesis's η rests on its 5 BLU corner error (an experiment at 500 RPM), which axislab does "
                "not reproduce (docs/contour.md)", path="corner 500 rpm"),
        SeedRow("velocity_spline", "eta_per_s", 850.0,
                "an experiment at 1000 RPM (≈ 7°, 78 BLU); with the thesis's constants this model does not get "
                "there: eq 3.18 needs 34 slave samples to stop, more than one master period's 32 (docs/contour.md, "
                "\"Corner at 1000 RPM\")", path="corner 1000 rpm"),
    ),
    "docs/compare.md, \"The thesis's plant\" (beside Table 4.7)")

#: The tables a scenario's ``seed`` may name.
TABLES = {t.name: t for t in (TABLE_4_1, TABLE_4_7)}


def seed_table(name):
    """The :class:`SeedTable` a scenario's ``seed`` names, or None for none; anything else is refused,
    naming the tables known.

    Examples
    --------
    >>> seed_table("Seethaler 1993, Table 4.1").rows[0].value
    0.225
    >>> seed_table("Table 9")
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: seed = 'Table 9': expected one of the seed tables axislab knows: ...
    """
    from axislab.exceptions import ScenarioError

    if name is None:
        return None
    if not isinstance(name, str) or name not in TABLES:
        raise ScenarioError("seed", name, "one of the seed tables axislab knows: " + ", ".join(f'"{k}"' for k in TABLES))
    return TABLES[name]
