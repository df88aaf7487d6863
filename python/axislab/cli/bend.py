"""``axislab bend``: bend parts to an angle with the proportional or the curvature algorithm (Oei ch. 5)."""

from __future__ import annotations

import dataclasses

from axislab.cli._legacy import _emit, _figures, _num


def _scenario(args):
    from axislab.bending import scenario as sc
    from axislab.bending.arm import BenderArm
    from axislab.bending.material import MATERIALS
    from axislab.bending.measure import ContinuityGauge
    from axislab.exceptions import InputError

    if args.scenario:
        s = sc.read(args.scenario)
    else:
        s = sc.BendScenario("bend", MATERIALS["phosphor-bronze"], BenderArm(), ContinuityGauge(), "curvature",
                            {"tolerance": 0.5, "max_iterations": 10}, (45.0,), 1, 0, 0.03)
    changes = {}
    if args.material:
        if args.material not in MATERIALS:
            raise InputError("--material", args.material, "one of " + ", ".join(MATERIALS))
        changes["material"] = MATERIALS[args.material]
    if args.hardening is not None:
        changes["material"] = changes.get("material", s.material).with_hardening(args.hardening)
    if args.angle:
        changes["angles"] = tuple(args.angle)
    if args.algorithm:
        changes["algorithm"] = args.algorithm
    opts = dict(s.options)
    if args.tolerance is not None:
        opts["tolerance"] = args.tolerance
    if args.max_iterations is not None:
        opts["max_iterations"] = args.max_iterations
    algorithm = changes.get("algorithm", s.algorithm)
    if algorithm == "proportional":
        opts.setdefault("gain", 0.75)
        if args.gain is not None:
            opts["gain"] = args.gain
        if args.bound is not None:
            opts["bound"] = args.bound
    else:
        for flag, value in (("--gain", args.gain), ("--bound", args.bound)):
            if value is not None:
                raise InputError(flag, value, "no value: it applies to --algorithm proportional only")
        opts.pop("gain", None)
        opts.pop("bound", None)
    changes["options"] = opts
    for key in ("parts", "seed", "spread"):
        if getattr(args, key) is not None:
            changes[key] = getattr(args, key)
    if args.mode or args.move or args.shaper:
        kw = {}
        if args.mode:
            kw["mode"] = args.mode
        if args.move:
            kw["move_kind"] = args.move
        if args.shaper:
            kw["shaper"] = None if args.shaper == "none" else args.shaper
        changes["arm"] = dataclasses.replace(s.arm, **kw)
    return dataclasses.replace(s, **changes)


def cmd_moves(args, s):
    """The arm's response to each move shape (Figs 4.3-4.9)."""
    from axislab.bending import studies
    from axislab.cli._legacy import table

    rows, moves = studies.move_study(s.arm)
    low = studies.low_gain_step(s.arm)
    sines = {f: studies.sinusoid_response(f, s.arm, cycles=20) for f in (0.5, 7.95)}
    cols = [("move (90°)", "move", str), ("reaches 90° [s]", "reach_time", _num),
            ("reaches 99 % [s]", "reach_99_time", _num), ("overshoot [%]", "overshoot_percent", lambda x: _num(x, 3)),
            ("settling [s]", "settling_time", _num), ("peak [deg]", "peak_deg", lambda x: f"{x:.2f}")]
    f, z = s.arm.closed_loop_mode()
    lines = [f"bender arm, {s.arm.mode} mode, Kp = {s.arm.kp}, Kd = {s.arm.kd}, T = {s.arm.period:g} s; "
             f"closed-loop mode {f:.2f} Hz, ζ = {z:.3f}", table(rows, cols),
             f"Fig 4.3, Kp = 6, Kd = 25000, 90° step: {low.final:.2f}° after 3 s "
             f"(steady-state error {90 - low.final:.2f}°, no integrator)"]
    lines += [f"Fig 4.6, {fr:g} Hz sinusoid: gain {g:.3f}, phase lag {ph:.1f}°" for fr, (g, ph) in sines.items()]
    payload = {"arm": {"mode": s.arm.mode, "kp": s.arm.kp, "kd": s.arm.kd, "period": s.arm.period,
                       "mode_frequency_hz": f, "mode_damping": z},
               "moves": rows, "low_gain_step_final_deg": low.final,
               "sinusoids": [{"frequency_hz": fr, "gain": g, "phase_lag_deg": ph} for fr, (g, ph) in sines.items()]}
    text = "\n".join(lines)
    if args.out:
        text += _figures(args, {"moves": studies.moves_figure(moves)})
    _emit(args, payload, text)
    return 0


def cmd_bend(args):
    """Bend to each angle; with ``--parts N`` a batch with Table 5.4's statistics."""
    from axislab.bending import algorithms
    from axislab.bending.batch import run_batch
    from axislab.bending.cell import BendingCell
    from axislab.cli._legacy import table

    s = _scenario(args)
    if args.moves:
        return cmd_moves(args, s)
    run = algorithms.curvature if s.algorithm == "curvature" else algorithms.proportional
    runs = [run(BendingCell(s.material, arm=s.arm, gauge=s.gauge, seed=s.seed + i), a, **s.options)
            for i, a in enumerate(s.angles)]
    lines = [f"{s.title}: {s.algorithm} algorithm, material {s.material.name} (yield {s.material.yield_angle:.2f}°, "
             f"hardening {s.material.hardening:g}), arm {s.arm.mode} {s.arm.move_kind}"
             + (f" + {s.arm.shaper}" if s.arm.shaper else "")]
    cols = [("bend", "step", str), ("commanded [deg]", "commanded_deg", lambda x: f"{x:.2f}"),
            ("measured [deg]", "measured_deg", lambda x: f"{x:.2f}"), ("error [deg]", "error_deg", lambda x: f"{x:.2f}"),
            ("time [s]", "elapsed_s", lambda x: f"{x:.2f}"), ("true [deg]", "true_deg", lambda x: f"{x:.2f}")]
    for r in runs:
        lines.append(f"\n{r.target:g}°: {r.status} after {len(r.iterations)} bends, {r.elapsed:.2f} s")
        lines.append(table([it.as_dict() for it in r.iterations], cols))
    payload = runs[0].summary() if len(runs) == 1 and s.parts == 1 else {"runs": [r.summary() for r in runs]}
    if s.parts > 1:
        rows = run_batch(s.material, s.angles, s.parts, algorithm=s.algorithm, seed=s.seed, spread=s.spread,
                         arm=s.arm, gauge=s.gauge, **s.options)
        bcols = [("desired", "desired", lambda x: f"{x:g}"), ("mean (bender)", "mean_bender", lambda x: f"{x:.2f}"),
                 ("std (bender)", "std_bender", lambda x: f"{x:.4f}"),
                 ("mean (protractor)", "mean_protractor", lambda x: f"{x:.2f}"),
                 ("std (protractor)", "std_protractor", lambda x: f"{x:.4f}"),
                 ("bends", "mean_iterations", lambda x: f"{x:.1f}"), ("time [s]", "mean_time", lambda x: f"{x:.1f}"),
                 ("outcomes", "statuses", lambda d: ", ".join(f"{k} {v}" for k, v in d.items()))]
        lines.append(f"\nbatch of {s.parts} parts per angle (Table 5.4), spread {s.spread:g}:")
        lines.append(table([dataclasses.asdict(r) for r in rows], bcols))
        payload["batch"] = [dataclasses.asdict(r) for r in rows]
    text = "\n".join(lines)
    if args.out:
        figs = {f"bends-{r.target:g}deg": r.plot() for r in runs}
        from axislab import plot

        fig = plot.figure()
        ax = fig.add_subplot()
        first = BendingCell(s.material, arm=s.arm, gauge=s.gauge, seed=s.seed).bend(s.angles[0]).move
        ax.plot(first.time, first.angle, label="arm")
        ax.plot(first.time, first.reference, ":", label="move")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("angle [deg]")
        ax.set_title(f"first move, {s.arm.move_kind} ({_num(first.reach_time(), 3)} s to the target)")
        ax.legend()
        ax.grid(True, alpha=0.3)
        figs["first-move"] = fig
        text += _figures(args, figs)
    _emit(args, payload, text)
    return 0


def add_parser(sub, common):
    """Register ``axislab bend``."""
    p = sub.add_parser("bend", help="bend parts to an angle (Oei 1996, ch. 5)",
                       description="Bend a part to each --angle with the proportional (eqs 5.3-5.4) or the "
                                   "curvature-compensation (eqs 5.7-5.14) algorithm, measuring by continuity "
                                   "(eqs 5.1-5.2). A scenario file gives every setting; options override it.")
    p.add_argument("scenario", nargs="?", help="optional bend scenario TOML (see examples/bend-45.toml)")
    p.add_argument("--angle", type=float, action="append", metavar="DEG", help="target angle (repeatable)")
    p.add_argument("--material", metavar="NAME", help="a named material (see docs/bending.md)")
    p.add_argument("--algorithm", choices=("curvature", "proportional"))
    p.add_argument("--gain", type=float, metavar="B", help="b of eq 5.3 (proportional)")
    p.add_argument("--bound", type=float, metavar="DEG", help="largest error used in eq 5.3 (proportional)")
    p.add_argument("--tolerance", type=float, metavar="DEG", help="tolerance band (default 0.5°)")
    p.add_argument("--hardening", type=float, metavar="X",
                   help="the material's hardening h: plastic slope over the elastic bending stiffness")
    p.add_argument("--max-iterations", type=int, metavar="N")
    p.add_argument("--parts", type=int, metavar="N", help="bend N parts per angle (Table 5.4's statistics)")
    p.add_argument("--spread", type=float, help="part-to-part variation of the material (relative)")
    p.add_argument("--seed", type=int)
    p.add_argument("--mode", choices=("linear", "card"), help="the arm's controller model")
    p.add_argument("--move", choices=("trapezoid", "half_sine", "step", "s_curve"))
    p.add_argument("--shaper", choices=("zv", "zvd", "ei", "none"))
    p.add_argument("--moves", action="store_true",
                   help="instead of bending, show the arm's response to each move shape (Figs 4.3-4.9)")
    common(p)
    p.set_defaults(func=cmd_bend)
    return p
