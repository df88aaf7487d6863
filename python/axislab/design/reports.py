"""The ``axislab design`` subcommands as library functions, each returning a :class:`~axislab.results.Report`.

============================  =====================================================  ==========================
function                      results                                                not ok when
============================  =====================================================  ==========================
:func:`loop_report`           one :class:`~axislab.design.loop_shape.LoopDesign`     ``infeasible``: the spec is
                              per ``[[loop]]``                                       missed, more than one gain
                                                                                     crossover, unstable loop
:func:`discretize_report`     one :class:`~axislab.design.discretisation.            ``unstable``: a stable pole
                              Discretisation` per system and method                  mapped onto or outside the
                                                                                     unit circle (forward rule)
:func:`card_report`           a :class:`~axislab.design.servo_card.CardRun` per      ``diverged`` run;
                              ``[card] gains`` pair, the                             ``infeasible`` search: no
                              :class:`~axislab.design.servo_card.CardSearch` and     pair met the spec
                              the best pair's run
:func:`third_order_report`    the criteria table's points and borders, the           ``diverged`` family member,
                              constrained ITAE, both border tables, the sample-rate  ``not_converged`` search
                              rule (and the step families)
============================  =====================================================  ==========================

A result that is not ok makes the command exit with code 3 (:attr:`~axislab.results.Report.exit_code`).
From Python (the same as ``axislab design loop examples/bender-design.toml``)::

    from axislab.design import loop_report
    report = loop_report("examples/bender-design.toml")
    print(report.table())
    [d.name for d in report.results if not d.ok]      # ['lead + PI', 'eq 3.6']
"""

from __future__ import annotations

import dataclasses
import os

from axislab.results import Report

__all__ = ["LoopReport", "DiscretizeReport", "CardReport", "ThirdOrderReport", "loop_report", "discretize_report",
           "card_report", "third_order_report"]


def _scenario(scenario):
    """``(DesignScenario, path)`` from a path or an already-read scenario."""
    from axislab.design import scenario as sc

    if isinstance(scenario, sc.DesignScenario):
        return scenario, scenario.path
    if not isinstance(scenario, (str, os.PathLike)):
        raise TypeError(f"scenario: expected a path or a DesignScenario, not {type(scenario).__name__}")
    return sc.read(scenario), os.fspath(scenario)


def _names(key, names, known):
    """``names`` (a list of strings, each in ``known``) or None."""
    from axislab.exceptions import InputError

    if names is None:
        return None
    if isinstance(names, str):
        names = [names]
    names = list(names)
    if not names:
        raise InputError(key, names, "at least one name")
    for n in names:
        if n not in known:
            raise InputError(key, n, "one of " + ", ".join(sorted(known)))
    return names


@dataclasses.dataclass(eq=False)
class LoopReport(Report):
    """The designs of a scenario's ``[[loop]]`` list: one table row each, then compensators and warnings."""

    def table(self):
        """The title and :func:`~axislab.design.loop_shape.loop_table` of the designs."""
        from axislab.design.loop_shape import loop_table

        return "\n".join([self.title, loop_table(self.results)]) if self.results else self.title


def loop_report(scenario, *, loops=None):
    """Run the ``[[loop]]`` designs of a design scenario on its ``[plant]`` (Oei 1996, ch. 3).

    Parameters
    ----------
    scenario : str, path or DesignScenario
        A design scenario file (keys in ``docs/design.md``) or one read by
        :func:`axislab.design.scenario.read`.
    loops : list of str, optional
        Run only these designs (and the earlier ones a ``lag`` or ``pi`` is built on); every one by default.

    Returns
    -------
    LoopReport
        One :class:`~axislab.design.loop_shape.LoopDesign` per design, in the scenario's order; a design
        that misses its spec is ``infeasible`` (the command exits 3), with the best design found and
        warnings saying why.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "d.toml"
    >>> _ = p.write_text('[plant]\\nkind = "tf"\\nnumerator = [1]\\ndenominator = [1, 2, 1]\\n'
    ...                  '[[loop]]\\nkind = "proportional"\\nphase_margin = "60 deg"\\n')
    >>> r = loop_report(p)
    >>> r.results[0].name, r.results[0].status, round(r.results[0].parameters["gain"], 3), r.exit_code
    ('proportional', 'ok', 4.0, 0)
    """
    from axislab.design import scenario as sc
    from axislab.exceptions import ScenarioError

    scen, path = _scenario(scenario)
    if not scen.loops:
        raise ScenarioError("loop", "missing", "at least one [[loop]] table")
    names = _names("loops", loops, {s.name for s in scen.loops})
    designs = sc.run_loops(scen.plant, scen.loops, names)
    if names is not None:
        designs = {n: d for n, d in designs.items() if n in names}
    return LoopReport("design loop", path, scen.title, list(designs.values()))


@dataclasses.dataclass(eq=False)
class DiscretizeReport(Report):
    """Every system of ``[discretize]`` by every method: one table row each."""

    period: float = 0.0

    def table(self):
        """The title, the period and one row per system and method."""
        from axislab.design.discretisation import discretisation_table

        lines = [self.title, f"T = {self.period:g} s; errors against the continuous response up to a tenth of "
                             "Nyquist"]
        if self.results:
            lines.append(discretisation_table(self.results))
        return "\n".join(lines)


def discretize_report(scenario):
    """Discretise the ``[plant]`` and the named ``[[loop]]`` designs by each method of ``[discretize]``.

    ZOH (Oei 1996, eqs 3.7-3.9), Tustin with an optional prewarp (eqs 4.1-4.2), the forward and backward
    rules (Pasch 1984, appendix ii) and matched pole-zero; see :func:`~axislab.design.discretisation.discretize`.

    Parameters
    ----------
    scenario : str, path or DesignScenario
        A design scenario with a ``[discretize]`` table (``docs/design.md``).

    Returns
    -------
    DiscretizeReport
        One :class:`~axislab.design.discretisation.Discretisation` per system × method, systems outermost,
        named ``SYSTEM: METHOD``; one is ``unstable`` (exit 3) when a stable continuous pole maps onto or
        outside the unit circle.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "d.toml"
    >>> _ = p.write_text('[plant]\\nkind = "zpk"\\ngain = 10\\nzeros = []\\npoles = [-1, -5]\\n'
    ...                  '[discretize]\\nperiod = "0.5 s"\\nmethods = ["zoh", "forward"]\\n')
    >>> r = discretize_report(p)
    >>> [(d.name, d.status) for d in r.results], r.exit_code
    ([('plant: zoh', 'ok'), ('plant: forward', 'unstable')], 3)
    """
    from axislab.design import scenario as sc
    from axislab.design.discretisation import discretize

    scen, path = _scenario(scenario)
    spec = sc.read_discretize(scen)
    loops = [n for n in spec.systems if n != "plant"]
    designs = sc.run_loops(scen.plant, scen.loops, loops) if loops else {}
    systems = {"plant": scen.plant, **{n: d.compensator for n, d in designs.items()}}
    results = [discretize(systems[name], spec.period, m, prewarp=spec.prewarp if m == "tustin" else None,
                          label=name)
               for name in spec.systems for m in spec.methods]
    return DiscretizeReport("design discretize", path, scen.title, results, period=spec.period)


@dataclasses.dataclass(eq=False)
class CardReport(Report):
    """The card's runs (one table row each) and the gain search (one line)."""

    reference: object = None
    period: float = 0.0

    def table(self):
        """The title, one row per run and the search's verdict."""
        from axislab.design.servo_card import CardRun, card_table

        runs = [r for r in self.results if isinstance(r, CardRun)]
        lines = [self.title]
        if runs:
            lines.append(card_table(runs))
        lines += [r.table() for r in self.results if not isinstance(r, CardRun)]
        return "\n".join(lines)

    def figures(self):
        """``card-response``, every run against the move, and each run's own ``NAME-response``."""
        import numpy as np

        from axislab.design.servo_card import CardRun
        from axislab.plot import figure, line_style

        runs = [r for r in self.results if isinstance(r, CardRun)]
        fig = figure()
        ax = fig.add_subplot()
        for i, r in enumerate(runs):            # a style per run however many pairs (matplotlib's cycle has 10)
            ts = r.timeseries()
            ax.plot(ts["time_s"], ts["output_counts"] / r.counts_per_unit, label=r.name, **line_style(i))
        if self.reference is not None:
            ax.plot(np.arange(len(self.reference)) * self.period, self.reference, ":", color="0.4", label="move")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("position [rad]")
        ax.legend(loc="best")
        ax.grid(True, alpha=0.3)
        return {"card-response": fig, **super().figures()}


def card_report(scenario, *, search=None):
    """Run the servo card's PD filter against the ``[plant]`` for each ``[card] gains`` pair, and search
    for the best pair (Oei 1996, sections 4.2-4.3, eqs 4.3-4.8), every run in the compiled core.

    Parameters
    ----------
    scenario : str, path or DesignScenario
        A design scenario with a ``[card]`` table (``docs/design.md``).
    search : bool, optional
        Override ``[card] search``.

    Returns
    -------
    CardReport
        A :class:`~axislab.design.servo_card.CardRun` per pair (``diverged`` if its loop left its bound);
        with the search, the :class:`~axislab.design.servo_card.CardSearch` (``infeasible`` when no pair met
        ``max_overshoot_percent`` and ``max_steady_state_error``) and the best pair's run,
        ``best: Kp=... Kd=...``. Either status makes the command exit 3.
    """
    from axislab.design import scenario as sc
    from axislab.design.servo_card import ServoCardFilter, card_run, search_pd
    from axislab.exceptions import InputError

    scen, path = _scenario(scenario)
    spec = sc.read_card(scen)
    if search is not None and not isinstance(search, bool):
        raise InputError("search", search, "True, False or None (the scenario's [card] search)")
    do_search = spec.search if search is None else search
    if not spec.gains and not do_search:
        raise InputError("search", search, "True: the scenario's [card] gives no gains to run")
    kw = dict(counts_per_unit=spec.counts_per_unit, output_scale=spec.output_scale)
    results = [card_run(ServoCardFilter(kp=kp, kd=kd), scen.plant, spec.reference, spec.period, **kw)
               for kp, kd in spec.gains]
    if do_search:
        found = search_pd(scen.plant, spec.reference, spec.period, max_overshoot_percent=spec.max_overshoot_percent,
                          max_steady_state_error=spec.max_steady_state_error, **kw)
        results.append(found)
        results.append(card_run(found.best, scen.plant, spec.reference, spec.period,
                                name=f"best: {found.best.label}", **kw))
    return CardReport("design card", path, scen.title, results, reference=spec.reference, period=spec.period)


THIRD_ORDER_TITLE = "Third-order root choice s^3 + Aω s^2 + Bω^2 s + ω^3 (Pasch 1984, ch. 5)"


@dataclasses.dataclass(eq=False)
class ThirdOrderReport(Report):
    """Pasch's chart: the criteria table (points, then the borders), the constrained ITAE, the border tables,
    the sample-rate rule and, if run, the step families."""

    def table(self):
        """The criteria table, the borders, the constrained ITAE and the rule; the families' tables."""
        from axislab.design.third_order import BorderTable, CriterionPoint, criteria_text

        points = [r for r in self.results if isinstance(r, CriterionPoint)]
        lines = [self.title, criteria_text(points)]
        lines += [r.table() for r in self.results if not isinstance(r, (CriterionPoint, BorderTable))]
        return "\n".join(lines)

    def figures(self):
        """``ab-chart`` (Fig 27), ``sample-rate-error`` (Fig 47) and each family's (Figs 34, 37, 39)."""
        from axislab.design.third_order import ab_chart

        return {"ab-chart": ab_chart(), **super().figures()}


def third_order_report(*, families=False):
    """Pasch's third-order root-choice chart (Pasch 1984, ch. 5, appendices i-ii), as one report.

    Parameters
    ----------
    families : bool, optional
        Also run the step-response families of the sampled loop (Figs 34, 37, 39), 47 runs in the core.

    Returns
    -------
    ThirdOrderReport
        The criteria table's :class:`~axislab.design.third_order.CriterionPoint` rows (eq 28, ω = 1) and
        :class:`~axislab.design.third_order.CriterionCurve` borders, the
        :class:`~axislab.design.third_order.ConstrainedItae` (eqs 43-45), the
        :class:`~axislab.design.third_order.BorderTable` of Figs 33 and 36, the
        :class:`~axislab.design.sample_rate.SampleRateRule` (appendix i) and, with ``families``, three
        :class:`~axislab.design.third_order_steps.StepFamily`. Not ok: a family member that ``diverged``, a
        minimisation ``not_converged``.

    Examples
    --------
    >>> r = third_order_report()
    >>> [x.name for x in r.results][-4:], r.exit_code
    (['constrained-itae', 'no-reversal-border', 'three-real-border', 'sample-rate-rule'], 0)
    """
    from axislab.design import third_order as t3
    from axislab.design import third_order_steps as steps
    from axislab.design.sample_rate import SampleRateRule

    if not isinstance(families, bool):
        raise TypeError(f"families: expected True or False, not {type(families).__name__}")
    results = list(t3.criteria_table())
    results.append(t3.constrained_itae())
    results.append(t3.BorderTable("no-reversal-border", "no-velocity-reversal border (Fig 33)",
                                  tuple(t3.border_table_no_reversal())))
    results.append(t3.BorderTable("three-real-border", "three-real-root border (Fig 36)",
                                  tuple(t3.border_table_three_real())))
    results.append(SampleRateRule.compute())
    if families:
        results += [steps.no_reversal_family(), steps.three_real_family(), steps.sample_period_family()]
    return ThirdOrderReport("design third-order", None, THIRD_ORDER_TITLE, results)
