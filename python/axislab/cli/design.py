"""``axislab design``: identification, loop design, discretisation, the servo card, the third-order chart.

Each subcommand prints a table, or JSON with ``--json``, and writes PNG plots into ``--out DIR``
(all written into a temporary folder first, then moved in).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import sys

import numpy as np

from axislab import plot


def _clean(x):
    """Plain JSON values: numpy scalars to floats, complex to [re, im], non-finite to None."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_clean(v) for v in x]
    if isinstance(x, (complex, np.complexfloating)):
        return [_clean(float(x.real)), _clean(float(x.imag))]
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


def _roots(r, digits=4):
    out = []
    for z in np.atleast_1d(r):
        z = complex(z)
        if abs(z.imag) < 1e-12 * max(1.0, abs(z.real)):
            out.append(f"{z.real:.{digits}g}")
        elif z.imag > 0:
            out.append(f"{z.real:.{digits}g}±{z.imag:.{digits}g}j")
    return ", ".join(out) or "-"


def _num(x, digits=4):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.{digits}g}"


def _emit(args, payload, text):
    if args.json:
        json.dump(_clean(payload), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(text)


def _slug(name):
    """A file name from a design's name: letters, digits and single dashes."""
    return re.sub(r"[^A-Za-z0-9]+", "-", name).strip("-").lower() or "design"


def _figures(args, figures):
    """Write ``{name: Figure}`` as ``DIR/name.png``, all or nothing; returns a line for the table's foot."""
    from axislab.cli._legacy import write_atomically

    def write(tmp):
        return [plot.save(fig, os.path.join(tmp, f"{_slug(name)}.png")) for name, fig in figures.items()]

    write_atomically(args.out, write)
    return f"\nplots written to {args.out}"


def cmd_identify(args):
    """Fit a transfer function to a measured frequency response."""
    from axislab.identify import fit_frequency_response, read_frequency_response_csv
    from axislab.cli._legacy import table

    w, mag, ph = read_frequency_response_csv(args.data)
    fit = fit_frequency_response(w, mag, ph, real_poles=args.real_poles, complex_poles=args.complex_poles,
                                 real_zeros=args.real_zeros, complex_zeros=args.complex_zeros,
                                 integrators=args.integrators, delay=args.delay)
    payload = {"data": str(args.data), "points": len(w), "gain": fit.gain, "poles": list(fit.poles),
               "zeros": list(fit.zeros), "integrators": args.integrators, "delay_s": fit.delay,
               "rms_magnitude_db": fit.rms_magnitude_db, "rms_phase_deg": fit.rms_phase_deg,
               "success": fit.success}
    rows = [{"what": "gain", "value": _num(fit.gain)}, {"what": "poles", "value": _roots(fit.poles)},
            {"what": "zeros", "value": _roots(fit.zeros)},
            {"what": "integrators", "value": str(args.integrators)},
            {"what": "delay [s]", "value": _num(fit.delay)},
            {"what": "rms error [dB]", "value": _num(fit.rms_magnitude_db, 3)},
            {"what": "rms error [deg]", "value": _num(fit.rms_phase_deg, 3)}]
    text = f"fit of {len(w)} points from {args.data}\n" + table(rows, [("quantity", "what", str), ("value", "value", str)])
    if args.out:
        text += _figures(args, {"fit": fit.plot()})
    _emit(args, payload, text)
    return 0


LOOP_COLUMNS = [
    ("design", "name", str), ("kind", "kind", str), ("feasible", "feasible", lambda x: "yes" if x else "NO"),
    ("crossover [rad/s]", "crossover", _num), ("PM [deg]", "phase_margin_deg", lambda x: _num(x, 3)),
    ("GM", "gain_margin", lambda x: _num(x, 3)), ("rise [s]", "rise_time", _num),
    ("overshoot [%]", "overshoot_percent", lambda x: _num(x, 3)), ("settle [s]", "settling_time", _num),
    ("ss error", "steady_state_error", lambda x: _num(x, 3)),
]


def _loop_row(name, d):
    s = d.summary()
    step = s.get("step", {}) if isinstance(s.get("step"), dict) else {}
    row = {"name": name, **s, **step}
    return row


def cmd_loop(args):
    """Run every ``[[loop]]`` design of a scenario on its plant."""
    from axislab.cli._legacy import table
    from axislab.design import scenario as sc

    scen = sc.read(args.scenario)
    if not scen.loops:
        raise sc.ScenarioError("loop", "missing", "at least one [[loop]] table")
    designs = sc.run_loops(scen.plant, scen.loops)
    rows = [_loop_row(n, d) for n, d in designs.items()]
    lines = [scen.title, table(rows, LOOP_COLUMNS)]
    for n, d in designs.items():
        lines.append(f"{n}: C(s) = {_tf_text(d.compensator)}")
        lines += [f"  warning: {w}" for w in d.warnings]
    if args.out:
        figs = {}
        for n, d in designs.items():
            figs[f"{n}-bode"] = d.bode_plot()
            figs[f"{n}-step"] = d.step_plot()
        lines.append(_figures(args, figs).lstrip("\n"))
    _emit(args, {"scenario": str(args.scenario), "title": scen.title,
                 "designs": [{"name": n, **d.summary()} for n, d in designs.items()]}, "\n".join(lines))
    return 0


def _tf_text(sys_):
    num = np.atleast_1d(np.squeeze(sys_.num[0][0]))
    den = np.atleast_1d(np.squeeze(sys_.den[0][0]))
    poly = lambda c: "[" + ", ".join(f"{v:.5g}" for v in c) + "]"  # noqa: E731
    return f"{poly(num)} / {poly(den)}"


def cmd_discretize(args):
    """Discretise the plant (and named designs) by each method of ``[discretize]``."""
    from axislab.cli._legacy import table
    from axislab.design import scenario as sc
    from axislab.design.discretisation import discretize

    scen = sc.read(args.scenario)
    spec = sc.read_discretize(scen)
    designs = sc.run_loops(scen.plant, scen.loops) if scen.loops else {}
    systems = {"plant": scen.plant, **{n: d.compensator for n, d in designs.items()}}
    rows, payload, figs = [], [], {}
    for name in spec.systems:
        for m in spec.methods:
            d = discretize(systems[name], spec.period, m, prewarp=spec.prewarp if m == "tustin" else None)
            # Near Nyquist every rule departs from the continuous response by construction; the
            # error that matters for a design is over the band a tenth of Nyquist and below.
            w = d.default_frequencies()
            cmp_ = d.bode(w[w <= d.nyquist / 10])
            err_db = float(np.max(np.abs(cmp_.magnitude_error_db())))
            err_deg = float(np.max(np.abs(cmp_.phase_error())))
            row = {"system": name, "method": m, "poles": _roots(d.poles, 6), "zeros": _roots(d.zeros, 6),
                   "max_err_db": err_db, "max_err_deg": err_deg}
            rows.append(row)
            payload.append({"system": name, "method": m, "period_s": spec.period, "prewarp": spec.prewarp,
                            "poles": list(d.poles), "zeros": list(d.zeros),
                            "numerator": list(np.squeeze(d.discrete.num[0][0])),
                            "denominator": list(np.squeeze(d.discrete.den[0][0])),
                            "max_magnitude_error_db": err_db, "max_phase_error_deg": err_deg})
            if args.out:
                figs[f"{name}-{m}"] = d.plot()
    cols = [("system", "system", str), ("method", "method", str), ("z poles", "poles", str),
            ("z zeros", "zeros", str), ("max |Δ| [dB]", "max_err_db", lambda x: _num(x, 3)),
            ("max |Δ| [deg]", "max_err_deg", lambda x: _num(x, 3))]
    text = (f"{scen.title}\nT = {spec.period:g} s; errors against the continuous response up to a tenth of "
            f"Nyquist\n" + table(rows, cols))
    if args.out:
        text += _figures(args, figs)
    _emit(args, {"scenario": str(args.scenario), "title": scen.title, "systems": payload}, text)
    return 0


def cmd_card(args):
    """Run the servo card's PD filter against the plant, or search for the best gains."""
    from axislab.cli._legacy import table
    from axislab.design import scenario as sc
    from axislab.design.servo_card import ServoCardFilter, search_pd

    scen = sc.read(args.scenario)
    spec = sc.read_card(scen)
    kw = dict(counts_per_unit=spec.counts_per_unit, output_scale=spec.output_scale)
    runs = {}
    for kp, kd in spec.gains:
        f = ServoCardFilter(kp=kp, kd=kd)
        runs[f"Kp={f.kp} Kd={f.kd}"] = (f, f.simulate(scen.plant, spec.reference, spec.period, **kw))
    search = None
    if spec.search:
        search = search_pd(scen.plant, spec.reference, spec.period, max_overshoot_percent=spec.max_overshoot_percent,
                           max_steady_state_error=spec.max_steady_state_error, **kw)
        f = search.best
        runs[f"best: Kp={f.kp} Kd={f.kd}"] = (f, f.simulate(scen.plant, spec.reference, spec.period, **kw))
    rows = []
    for name, (f, r) in runs.items():
        info = r.step_info()
        rows.append({"filter": name, "zero": f.zero(), "status": r.status,
                     "saturated_fraction": float(np.mean(r.saturated)), **info})
    cols = [("filter", "filter", str), ("zero (4.8)", "zero", lambda x: f"{x:.6f}"), ("status", "status", str),
            ("rise [s]", "rise_time", _num), ("overshoot [%]", "overshoot_percent", lambda x: _num(x, 3)),
            ("settle [s]", "settling_time", _num), ("ss error [rad]", "steady_state_error", _num),
            ("saturated", "saturated_fraction", lambda x: f"{100 * x:.1f} %")]
    text = scen.title + "\n" + table(rows, cols)
    if search is not None:
        text += (f"\nsearch over {len(search.candidates)} (Kp, Kd) pairs: "
                 + ("spec met" if search.feasible else "INFEASIBLE, best found shown"))
    if args.out:
        fig = plot.figure()
        ax = fig.add_subplot()
        for name, (_, r) in runs.items():
            ax.plot(r.time, r.output, label=name)
        ax.plot(np.arange(len(spec.reference)) * spec.period, spec.reference, ":", color="0.4", label="move")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("position [rad]")
        ax.legend()
        ax.grid(True, alpha=0.3)
        text += _figures(args, {"card-response": fig})
    _emit(args, {"scenario": str(args.scenario), "title": scen.title, "runs": rows,
                 "search": search.summary() if search else None}, text)
    return 0


def cmd_third_order(args):
    """Pasch's root-choice chart: criteria, borders, constrained ITAE, families and the sample-rate rule."""
    from axislab.cli._legacy import table
    from axislab.design import sample_rate, third_order, third_order_steps

    crit = third_order.criteria_table()
    citae = third_order.constrained_itae()
    points = [r for r in crit if isinstance(r, third_order.CriterionPoint)]
    curves = [r for r in crit if not isinstance(r, third_order.CriterionPoint)]
    rows = [{"name": r.name, "A": r.A, "B": r.B, "source": r.source, "overshoot_percent": r.overshoot,
             "settling_time": r.settling_time, "itae": r.itae, "region": r.region,
             "roots": list(r.roots)} for r in points]
    cols = [("criterion", "name", str), ("A", "A", lambda x: _num(x, 4)), ("B", "B", lambda x: _num(x, 4)),
            ("source", "source", str), ("overshoot [%]", "overshoot_percent", lambda x: _num(x, 3)),
            ("settle 2% [ω=1]", "settling_time", lambda x: _num(x, 4)), ("ITAE", "itae", lambda x: _num(x, 4)),
            ("region", "region", str)]
    borders = [f"{c.name}: {c.description}" for c in curves]
    rule = sample_rate.sample_rate_rule()
    text = "\n".join([
        "Third-order root choice s^3 + Aω s^2 + Bω^2 s + ω^3 (Pasch 1984, ch. 5)",
        table(rows, cols),
        *borders,
        f"constrained ITAE (no-velocity-reversal border, ω = 1): ζ = {citae.zeta:.4f}, "
        f"A = {citae.A:.4f}, B = {citae.B:.4f}, ITAE = {citae.itae:.4f}",
        f"sample-rate rule (appendix i, corrected): second difference needs {rule:.1f}× the signal frequency "
        "for the error of a first difference at 10×",
    ])
    payload = {"criteria": rows, "borders": [{"name": c.name, "description": c.description} for c in curves],
               "constrained_itae": dataclasses.asdict(citae),
               "no_reversal_border": [dataclasses.asdict(r) for r in third_order.border_table_no_reversal()],
               "three_real_border": [dataclasses.asdict(r) for r in third_order.border_table_three_real()],
               "sample_rate_rule": rule}
    if args.out:
        fams = {"family-no-reversal": third_order_steps.no_reversal_family(),
                "family-three-real": third_order_steps.three_real_family(),
                "family-sample-period": third_order_steps.sample_period_family()}
        figs = {"ab-chart": third_order.ab_chart(), "sample-rate-error": sample_rate.sample_rate_plot(),
                **{k: f.plot() for k, f in fams.items()}}
        payload["families"] = {k: f.table() for k, f in fams.items()}
        text += _figures(args, figs)
    _emit(args, payload, text)
    return 0


def add_parser(sub, common):
    """Register ``axislab design`` and its subcommands on the top-level subparsers ``sub``."""
    d = sub.add_parser("design", help="servo loop design: identify, loop, discretize, card, third-order",
                       description="Servo loop design (Oei 1996 ch. 2-4, Pasch 1984 ch. 5).")
    dsub = d.add_subparsers(dest="design_command", metavar="SUBCOMMAND", parser_class=type(d))
    d.set_defaults(func=lambda a: (d.print_help(sys.stderr), 2)[1], debug=False)

    p = dsub.add_parser("identify", help="fit a transfer function to frequency-response data (CSV)",
                        description="Fit poles, zeros, integrators and a delay to measured (frequency, "
                                    "magnitude, phase) data by weighted least squares (Oei 1996, 2.5.1).")
    p.add_argument("data", help="CSV with columns frequency_rad_s (or frequency_hz), magnitude (or "
                                "magnitude_db), phase_deg")
    for k in ("real-poles", "complex-poles", "real-zeros", "complex-zeros"):
        p.add_argument(f"--{k}", type=int, default=0, metavar="N", help=f"number of {k.replace('-', ' ')}"
                       + (" (pairs)" if "complex" in k else ""))
    p.add_argument("--integrators", type=int, default=0, metavar="N",
                   help="free integrators (negative: differentiators)")
    p.add_argument("--delay", action="store_true", help="fit a time delay too")
    common(p)
    p.set_defaults(func=cmd_identify)

    for name, func, helptext in [
        ("loop", cmd_loop, "compensator designs ([[loop]]) on a scenario's plant"),
        ("discretize", cmd_discretize, "discretise the plant and designs ([discretize])"),
        ("card", cmd_card, "the servo card's PD filter against the plant ([card])"),
    ]:
        p = dsub.add_parser(name, help=helptext, description=func.__doc__)
        p.add_argument("scenario", help="design scenario TOML (see examples/bender-design.toml)")
        common(p)
        p.set_defaults(func=func)

    p = dsub.add_parser("third-order", help="Pasch's third-order root-choice chart and families",
                        description=cmd_third_order.__doc__)
    common(p)
    p.set_defaults(func=cmd_third_order)
