"""Every ``axislab`` command and every Python snippet in README.md and docs/ runs as written.

Commands are taken from ``sh`` code blocks and from inline code that starts with ``axislab `` and names
an example (not those with a placeholder such as ``SCENARIO`` or ``DIR``); each must exit 0 or 3 (3: a run that is, as the
docs say, not ok), never 1 (a bug) or 2 (bad input). ``--out``/``--csv`` folders and ``-o`` files go to
a temporary folder. Python blocks of one page run in order in one namespace, from the repository's root, as a
reader pasting them would.
"""

import contextlib
import io
import pathlib
import re
import shlex

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
PLACEHOLDER = re.compile(r"\b[A-Z][A-Z_]{2,}\b|\.\.\.|<|>")


def _commands(text):
    out = []
    for lang, block in re.findall(r"```(\w*)\n(.*?)```", text, re.S):
        if lang not in ("sh", "bash", "console"):
            continue
        for line in block.splitlines():
            line = line.split(" #", 1)[0].strip().lstrip("$ ").strip()
            for part in line.split("&&"):
                part = re.split(r"\s(?:\|\|?|>|2>|;)\s", part)[0].strip()  # the command, not its plumbing
                if part.startswith("axislab "):
                    out.append(part)
    # Inline code that names an example is a recipe too (``axislab contour`` alone is a mention).
    for span in re.findall(r"`(axislab [^`]+)`", text):
        if "examples/" in span and not PLACEHOLDER.search(span):
            out.append(span.strip())
    return out


def _snippets(text):
    return [b for lang, b in re.findall(r"```(\w*)\n(.*?)```", text, re.S) if lang == "python"]


COMMANDS = sorted({(p.name, c) for p in PAGES for c in _commands(p.read_text(encoding="utf-8"))})
SNIPPETS = [(p.name, s) for p in PAGES if (s := _snippets(p.read_text(encoding="utf-8")))]


def test_the_pages_have_recipes():
    assert len(COMMANDS) > 20 and len(SNIPPETS) > 8


@pytest.fixture
def at_root(monkeypatch):
    monkeypatch.chdir(ROOT)


@pytest.mark.parametrize("page,command", COMMANDS, ids=[f"{p}: {c[:60]}" for p, c in COMMANDS])
def test_command_runs_as_written(page, command, at_root, tmp_path):
    from axislab.cli import main

    argv = shlex.split(command)[1:]
    for i, a in enumerate(argv[:-1]):
        if a in ("--out", "--csv"):
            argv[i + 1] = str(tmp_path / a.strip("-"))
        elif a in ("-o", "--output"):          # a file written (axislab report): its name, in tmp_path
            argv[i + 1] = str(tmp_path / pathlib.Path(argv[i + 1]).name)
    if argv and argv[0] == "examples" and len(argv) > 1:
        argv[1] = str(tmp_path / "examples-copy")
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        code = main(argv)
    assert code in (0, 3), f"{page}: `{command}` exited {code}: {err.getvalue()[-500:]}"


@pytest.mark.parametrize("page,blocks", SNIPPETS, ids=[p for p, _ in SNIPPETS])
def test_snippets_run_as_written(page, blocks, at_root):
    namespace = {"__name__": f"recipes_{page}"}
    for k, code in enumerate(blocks):
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                exec(compile(code, f"{page}[python block {k + 1}]", "exec"), namespace)
        except Exception as e:  # the message names the page and the block
            raise AssertionError(f"{page}, python block {k + 1} fails: {type(e).__name__}: {e}") from e


def test_the_functions_docs_cli_names_exist():
    # docs/cli.md's table: each command's one public function.
    import importlib

    names = re.findall(r"`(axislab\.[\w.]+)\(", (ROOT / "docs" / "cli.md").read_text(encoding="utf-8"))
    assert len(names) >= 14
    for path in names:
        module, _, function = path.rpartition(".")
        assert callable(getattr(importlib.import_module(module), function)), path
