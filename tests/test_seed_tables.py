"""A scenario's ``seed`` (docs/scenario.md): the seed's table beside axislab's numbers in the report
(docs/report.md), each row with its reason. Reference values: Seethaler (1993) Table 4.1 (time [s], path
error [BLU] of the simulated corner at 500 RPM) and Table 4.7 (η [1/s], eq 4.9), as printed."""

import re

import pytest

from axislab import examples
from axislab.cli import main
from axislab.contour.seed_tables import TABLE_4_1, TABLE_4_7

# Seethaler (1993) Table 4.1, as printed: strategy -> (time [s], path error [BLU]).
PRINTED_4_1 = {"simple_servo": (0.2250, 260), "static_error": (0.6800, 7), "velocity_spline": (0.2850, 5),
               "velocity_feedforward": (0.2875, 45), "constant_jerk": (0.2795, 5)}
# Table 4.7, as printed: (algorithm, speed) -> η.
PRINTED_4_7 = {("zpetc", "corner 500 rpm"): 375, ("ccc", "corner 500 rpm"): 750,
               ("velocity_spline", "corner 500 rpm"): 1500, ("velocity_spline", "corner 1000 rpm"): 850}


def test_the_tables_hold_the_printed_numbers_and_a_reason_for_each():
    got = {}
    for r in TABLE_4_1.rows:
        got.setdefault(r.kind, {})[r.quantity] = r.value
    assert {k: (v["traverse_time_s"], v["max_path_error_blu"]) for k, v in got.items()} == PRINTED_4_1
    assert {(r.kind, r.path): r.value for r in TABLE_4_7.rows} == PRINTED_4_7
    assert all(len(r.why) > 10 for r in TABLE_4_1.rows + TABLE_4_7.rows)


def _seed_rows(text):
    i = text.index("<h2>Beside the seed")
    body = text[i:text.index("</table>", i)]
    rows = re.findall(r"<tr>(.*?)</tr>", body)[1:]
    return [[re.sub(r"<[^>]+>", "", c) for c in re.findall(r"<td[^>]*>(.*?)</td>", row)] for row in rows]


def test_the_corner_report_puts_table_4_1_beside_its_runs(tmp_path):
    from axislab.contour.report import contour_report

    scenario = examples.path("ubc-corner-500rpm.toml")
    out = tmp_path / "c.html"
    assert main(["report", str(scenario), "-o", str(out)]) == 0
    rows = _seed_rows(out.read_text(encoding="utf-8"))
    runs = {r.controller.name: r.to_dict() for r in contour_report(scenario).results}
    # Two rows (time, error) for each of the table's five strategies; the absolute error criterion (eq 3.12)
    # is not in the table.
    assert len(rows) == 10 and not any(r[0] == "absolute error criterion" for r in rows)
    for name, _path, quantity, seed, mine, ratio, why in rows:
        key = "traverse_time_s" if quantity.startswith("time") else "max_path_error_blu"
        assert float(mine) == pytest.approx(runs[name][key], rel=1e-5)
        assert float(ratio) == pytest.approx(float(mine) / float(seed), rel=1e-4)
        assert why
    # The velocity spline's time reproduces (0.2855 against 0.285 s); its error does not (docs/contour.md).
    vs = {r[2]: float(r[4]) / float(r[3]) for r in rows if r[0] == "velocity spline"}
    assert vs["time [s]"] == pytest.approx(1.0, abs=0.01) and vs["max err [BLU]"] > 10


def test_an_unknown_seed_table_exits_2_naming_the_known_ones(tmp_path, capsys):
    text = examples.path("ubc-corner-500rpm.toml").read_text(encoding="utf-8")
    bad = tmp_path / "c.toml"
    bad.write_text(text.replace('seed = "Seethaler 1993, Table 4.1"', 'seed = "Table 4.1"'), encoding="utf-8")
    out = tmp_path / "c.html"
    assert main(["report", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "seed = 'Table 4.1'" in err and '"Seethaler 1993, Table 4.1"' in err and not out.exists()
    assert main(["contour", str(bad)]) == 2
