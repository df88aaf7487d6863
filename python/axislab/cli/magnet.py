"""``axislab magnet``: the clamp's force against current, the coil's duty, and a design search (Oei ch. 6)."""

from __future__ import annotations

import numpy as np

from axislab import plot
from axislab.cli._legacy import _emit, _figures


def cmd_magnet(args):
    """Force against current by eq 6.24, the thesis's method and the non-linear circuit; coil figures."""
    from axislab.cli._legacy import table
    from axislab.magnet import design as ds
    from axislab.magnet import scenario as sc
    from axislab.magnet.circuit import INCH, LBF, circuit_force, ideal_force, thesis_force
    from axislab.magnet.coil import continuous_duty

    s = sc.read(args.scenario)
    n, core, x = s.coil.turns, s.core, s.gap
    rows = []
    for i in s.currents:
        circ = circuit_force(core, s.curve, n, i, x)
        thes = thesis_force(core, s.curve, n, i, x)
        duty = continuous_duty(s.coil, core, i)
        rows.append({"current_a": i, "ideal_lbf": ideal_force(i, n, core.core_area, core.ring_area, x) / LBF,
                     "thesis_method_lbf": thes.force / LBF, "circuit_lbf": circ.force / LBF,
                     "core_flux_density_t": circ.core_flux_density, "ring_flux_density_t": circ.ring_flux_density,
                     "power_w": duty.power, "current_density_a_mm2": duty.current_density / 1e6,
                     "temperature_rise_k": duty.temperature_rise})
    cols = [("I [A]", "current_a", lambda v: f"{v:g}"), ("ideal (6.24) [lbf]", "ideal_lbf", lambda v: f"{v:.1f}"),
            ("thesis method [lbf]", "thesis_method_lbf", lambda v: f"{v:.1f}"),
            ("circuit [lbf]", "circuit_lbf", lambda v: f"{v:.1f}"), ("B core [T]", "core_flux_density_t",
                                                                     lambda v: f"{v:.3f}"),
            ("power [W]", "power_w", lambda v: f"{v:.2f}"), ("J [A/mm²]", "current_density_a_mm2",
                                                              lambda v: f"{v:.2f}"),
            ("ΔT [K]", "temperature_rise_k", lambda v: f"{v:.1f}")]
    lines = [s.title,
             f"core r1 {core.core_radius / INCH:g} in, winding {core.winding_width / INCH:g} in, ring "
             f"{core.ring_width / INCH:g} in (A1 {core.core_area / INCH**2:.2f} in², A2 {core.ring_area / INCH**2:.2f} "
             f"in²), depth {core.depth / INCH:g} in; {s.curve.name}; {n} turns AWG {s.coil.wire_gauge}"
             f" ({'fits' if s.coil.fits(core) else 'does NOT fit'} the window); gap {x / INCH:.4g} in",
             table(rows, cols)]
    payload = {"scenario": str(args.scenario), "title": s.title, "rows": rows}
    if s.design is not None:
        best, cands = ds.search(core, s.curve, **s.design)
        feasible = sorted((c for c in cands if c.feasible), key=lambda c: c.power)[:5]
        lines.append(f"\ndesign search for {s.design['target_force'] / LBF:.0f} lbf × {s.design['margin']:g}: "
                     f"{len(cands)} candidates, {sum(c.feasible for c in cands)} feasible; the five of least power:")
        dcols = [("turns", "turns", str), ("AWG", "wire_gauge", str), ("gap [in]", "gap_in", lambda v: f"{v:.3f}"),
                 ("I [A]", "current", lambda v: f"{v:.3f}"), ("power [W]", "power", lambda v: f"{v:.2f}"),
                 ("J [A/mm²]", "j", lambda v: f"{v:.2f}"), ("ΔT [K]", "temperature_rise", lambda v: f"{v:.1f}")]
        drows = [{**c.__dict__, "gap_in": c.gap / INCH, "j": c.current_density / 1e6} for c in feasible]
        lines.append(table(drows, dcols))
        payload["design"] = {"best": {**best.__dict__, "gap_in": best.gap / INCH},
                             "feasible": len([c for c in cands if c.feasible]), "candidates": len(cands)}
    text = "\n".join(lines)
    if args.out:
        fig = plot.figure()
        ax = fig.add_subplot()
        i = np.array([r["current_a"] for r in rows])
        ax.plot(i, [r["ideal_lbf"] for r in rows], ":", label="infinitely permeable iron (eq 6.24)")
        ax.plot(i, [r["thesis_method_lbf"] for r in rows], "s-", label="thesis's method (6.25-6.37)")
        ax.plot(i, [r["circuit_lbf"] for r in rows], "o-", label="non-linear circuit")
        ax.set_xlabel("current [A]")
        ax.set_ylabel("force [lbf]")
        ax.set_title(f"Clamp force, {n} turns, gap {x / INCH:.4g} in (Fig 6.13)")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        fig2 = plot.figure()
        ax2 = fig2.add_subplot()
        b = np.linspace(0, max(s.curve.B), 400)
        ax2.plot(s.curve.field(b), b, label=s.curve.name)
        ax2.plot(s.curve.H, s.curve.B, "k.", label="tabulated")
        for r in rows:
            ax2.axhline(r["core_flux_density_t"], color="0.8", lw=0.7)
        ax2.set_xscale("symlog", linthresh=100)
        ax2.set_xlabel("H [A/m]")
        ax2.set_ylabel("B [T]")
        ax2.set_title("B-H curve with the core's operating points (Fig 6.10)")
        ax2.legend(fontsize=8)
        ax2.grid(True, alpha=0.3)
        text += _figures(args, {"force-vs-current": fig, "bh-curve": fig2})
    _emit(args, payload, text)
    return 0


def add_parser(sub, common):
    """Register ``axislab magnet``."""
    p = sub.add_parser("magnet", help="the clamp's electromagnet (Oei 1996, ch. 6)",
                       description="Force against current of a pot-core electromagnet by eq 6.24, the thesis's "
                                   "permeability iteration and the non-linear magnetic circuit; coil duty; a "
                                   "design search.")
    p.add_argument("scenario", help="magnet scenario TOML (see examples/clamp-magnet.toml)")
    common(p)
    p.set_defaults(func=cmd_magnet)
    return p
