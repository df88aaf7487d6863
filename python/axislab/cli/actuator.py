"""``axislab actuator``: the hybrid actuator's step responses and the thesis's studies (Pasch ch. 5-6)."""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab import plot
from axislab.cli._legacy import _clean, _emit, _figures, _num


def _step_rows(scen):
    from axislab.actuators import simulate

    rows, runs = [], []
    for s in scen.steps:
        act = scen.actuator if s.model == "nonlinear" else scen.actuator.linear()
        # The linear model has no hold mode (its brake is a torque source) and exact counts.
        ctrl = scen.controller if s.model == "nonlinear" else \
            dataclasses.replace(scen.controller, quantize=False, hold_band=0.0)
        n = max(2, int(round(s.duration / ctrl.period)))
        run = simulate(act, ctrl, np.full(n, s.size), disturbance=s.disturbance, offset_error=s.offset_error,
                       start_holding=s.start_holding)
        rows.append({"name": s.name, "model": s.model, "size": s.size, **run.summary(),
                     "final_error": float(s.size - run.position[-1])})
        runs.append((s.name, run))
    return rows, runs


def _region_figure(actuator):
    fig = plot.figure(7.0, 4.5)
    ax = fig.add_subplot()
    w = np.linspace(-0.3, 1.05, 600) * actuator.motor.speeds[-2]
    low, high = actuator.operating_region(w)
    ax.fill_between(w, low, high, alpha=0.3, label="operating region, air on (+)")
    ax.plot(w, actuator.motor.torque(np.maximum(w, 0)), label="air motor")
    ax.axvline(0, color="0.3", lw=0.8)
    ax.axhline(0, color="0.3", lw=0.8)
    ax.set_xlabel("speed [rad/s]")
    ax.set_ylabel("net torque [N·m]")
    ax.set_title("Hybrid actuator torque-speed region (Pasch Fig 24)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return fig


def cmd_actuator(args):
    """Run every ``[[step]]`` of an actuator scenario and the studies it lists."""
    from axislab.actuators import scenario as sc
    from axislab.actuators import studies as st
    from axislab.cli._legacy import table

    scen = sc.read(args.scenario)
    K, kv, ka = scen.controller.gains(scen.actuator)
    ks, kacc, vpc = scen.actuator.analog_loop()
    rows, runs = _step_rows(scen)
    cols = [("step", "name", str), ("status", "status", str), ("rise [s]", "rise_time", _num),
            ("overshoot [%]", "overshoot_percent", lambda x: _num(x, 3)), ("settle [s]", "settling_time", _num),
            ("final error [counts]", "final_error", lambda x: _num(x, 3)),
            ("reverses", "velocity_reverses", lambda x: "yes" if x else "no"),
            ("D/A saturated", "dac_saturated_fraction", lambda x: f"{100 * x:.0f} %")]
    lines = [scen.title,
             f"gains (eqs 50-52, A = {scen.controller.A:g}, B = {scen.controller.B:g}, ω = "
             f"{scen.controller.omega:g} rad/s): K = {K:.4g}, Kv = {kv:.4g} s, Ka = {ka:.4g} s²; "
             f"analog loop: K_s = {ks:.4g} A·s/rad, K_a = {kacc:.4g} A·s²/rad, i_off = "
             f"{scen.actuator.offset_current():.4g} A",
             table(rows, cols)]
    payload = {"scenario": str(args.scenario), "title": scen.title,
               "gains": {"K": K, "Kv": kv, "Ka": ka, "velocity_loop_gain": ks, "velocity_loop_damping": kacc,
                         "offset_current": scen.actuator.offset_current()},
               "steps": rows, "studies": {}}
    figs = {"operating-region": _region_figure(scen.actuator)} if args.out else {}
    for name, run in runs:
        if args.out:
            figs[f"step-{name}"] = run.plot()
    for study in scen.studies:
        if study in ("no_reversal_border", "three_real_border"):
            s = st.border_study("no_reversal" if study == "no_reversal_border" else "three_real",
                                actuator=scen.actuator, hold_band=scen.controller.hold_band or 3.0)
            best = st.least_sensitive(s)
            eq = min(s.rows, key=lambda r: abs(r["A"] - 3.0) + abs(r["B"] - 3.0))
            lines.append(f"{s.title}: least sensitive to the non-linearities at A = {best['A']:.3f}, "
                         f"B = {best['B']:.3f} (RMS departure {100 * best['rms_difference']:.1f} % of the step); "
                         f"A = B = 3: {100 * eq['rms_difference']:.1f} %")
            payload["studies"][study] = {"rows": s.table(), "least_sensitive": best}
        elif study == "sample_periods":
            s = st.sample_period_study(actuator=scen.actuator)
            lines.append(s.title + ": " + "; ".join(
                f"{r['member']} overshoot {r['overshoot_percent']:.2f} %" + (" (reverses)" if r["velocity_reverses"]
                                                                           else "") for r in s.rows))
            payload["studies"][study] = {"rows": s.table()}
        elif study == "step_sizes":
            s, first = st.step_size_study(actuator=scen.actuator)
            lines.append(f"{s.title}: first overshoot above 0.5 % at {_num(first, 4)} counts")
            payload["studies"][study] = {"rows": s.table(), "first_overshooting_size": first}
        else:
            d = st.disturbance_study(actuator=scen.actuator, hold_band=scen.controller.hold_band or 3.0)
            for k, s in d.items():
                lines.append(f"final error against {k}: " + "; ".join(
                    f"{r[k]:g} → {r['final_error']:.2f}" for r in s.rows))
            payload["studies"][study] = {k: s.table() for k, s in d.items()}
            s = None
        if args.out and s is not None:
            figs[f"study-{study}"] = s.plot()
    text = "\n".join(lines)
    if args.out:
        text += _figures(args, figs)
    _emit(args, _clean(payload), text)
    return 0


def add_parser(sub, common):
    """Register ``axislab actuator`` on the top-level subparsers ``sub``."""
    p = sub.add_parser("actuator", help="the hybrid air-motor / particle-brake actuator (Pasch 1984)",
                       description="Step responses of the hybrid actuator under its digital controller, and "
                                   "the thesis's studies (Figs 34-40, 44-46).")
    p.add_argument("scenario", help="actuator scenario TOML (see examples/hybrid-actuator.toml)")
    common(p)
    p.set_defaults(func=cmd_actuator)
    return p


