"""A fixed sample of the bad-input campaign of ``tests/fuzz_cli.py`` over every subcommand.

``AXISLAB_FUZZ_CASES`` (default 250) and ``AXISLAB_FUZZ_SEED`` (default 2026) choose the sample;
``python tests/fuzz_cli.py --cases 3000`` runs a larger budget and prints the tally by subcommand.
"""

import importlib.util
import os
import pathlib

import pytest

_spec = importlib.util.spec_from_file_location("fuzz_cli", pathlib.Path(__file__).with_name("fuzz_cli.py"))
fuzz = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fuzz)

N = int(os.environ.get("AXISLAB_FUZZ_CASES", "250"))
SEED = int(os.environ.get("AXISLAB_FUZZ_SEED", "2026"))
CASES = fuzz.cases(SEED, N)


def test_the_sample_covers_every_subcommand_and_kind_of_change():
    commands = {c[2][0] if c[2][0] != "design" else " ".join(c[2][:2]) for c in CASES}
    assert {"contour", "compare", "size", "actuator", "bend", "magnet", "locate"} <= commands
    kinds = {c[3][0] for c in CASES}
    assert {"value", "file", "out", "flags"} <= kinds or N < 40


@pytest.mark.parametrize("case", CASES, ids=[c[0][:70] for c in CASES])
def test_bad_input_ends_as_a_person_would_want(case):
    code, stderr, seconds = fuzz.run_case(case)
    assert fuzz.verdict(case, code, stderr, seconds) is None, (code, stderr[-300:])
