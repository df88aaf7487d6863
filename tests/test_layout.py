"""The package's layout: no import circles (at module level or inside functions), every module imports
on its own, the CLI imports no library at start, and ``axislab contour`` loads no plotting or
python-control."""

import ast
import pathlib
import subprocess
import sys

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parent.parent / "python" / "axislab"


def _module_name(path):
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


MODULES = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
COMPILED = {"axislab._core"}          # the extension module: imported, but has no source to read


def _resolve(name):
    """The module an import of ``name`` loads (the longest known prefix)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(module, path):
    """Every axislab module ``module`` imports, anywhere in its text (module level or in functions)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")
                parent = parent[: len(parent) - node.level + 1]
                base = ".".join(parent + ([base] if base else []))
            # ``from a import b`` loads a.b when b is a module, else a.
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
        else:
            continue
        for n in names:
            if n.split(".")[0] == "axislab":
                target = _resolve(n)
                if target and target != module:
                    out.add(target)
    return out


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def _cycles(graph):
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10 * len(graph)))
    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_circles():
    # A package's __init__ that imports its own submodules would close a circle with every submodule that
    # imports the package: the packages export lazily (axislab._lazy) instead.
    assert _cycles(GRAPH) == []


def test_no_module_imports_a_private_name_from_another_package():
    # Private helpers stay inside their subpackage; what two subpackages share is public and documented.
    offenders = []
    for m, p in MODULES.items():
        home = m.rpartition(".")[0] if p.name != "__init__.py" else m
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("axislab"):
                there = node.module if node.module in MODULES and MODULES[node.module].name == "__init__.py" \
                    else node.module.rpartition(".")[0]
                for a in node.names:
                    full = f"{node.module}.{a.name}"
                    if a.name.startswith("_") and not a.name.startswith("__") and full not in MODULES \
                            and full not in COMPILED and there != home:
                        offenders.append(f"{m}: from {node.module} import {a.name}")
    assert offenders == []


def _run(code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


def test_every_module_imports_on_its_own():
    names = sorted(m for m in MODULES if not m.endswith("__main__"))
    code = ("import importlib, sys\nbad = []\nfor n in %r:\n    for k in [k for k in sys.modules if k.startswith('axislab')]:\n"
            "        del sys.modules[k]\n    try:\n        importlib.import_module(n)\n    except Exception as e:\n"
            "        bad.append(f'{n}: {e!r}')\nprint('\\n'.join(bad))" % names)
    p = _run(code)
    assert p.returncode == 0 and p.stdout.strip() == "", p.stdout + p.stderr


def test_the_cli_starts_without_the_library():
    p = _run("import sys\nfrom axislab.cli import build_parser\nbuild_parser()\n"
             "print(sorted(m for m in ('numpy', 'scipy', 'matplotlib', 'control', 'pint') if m in sys.modules))")
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr


@pytest.mark.parametrize("example", ["ubc-corner-500rpm.toml", "ubc-gcode.toml"])
def test_contour_loads_no_plotting_or_control(example):
    path = PACKAGE / "data" / "examples" / example
    p = _run("import io, sys, contextlib\nfrom axislab.cli import main\n"
             f"with contextlib.redirect_stdout(io.StringIO()):\n    main(['contour', {str(path)!r}, '--json'])\n"
             "print(sorted(m for m in ('matplotlib', 'control', 'scipy.signal', 'scipy.optimize') if m in sys.modules))")
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr


def test_no_two_public_classes_share_a_name():
    # One name, one idea: a reader who meets `Study` must not have to ask which.
    seen = {}
    for m, p in MODULES.items():
        for node in ast.parse(p.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                seen.setdefault(node.name, []).append(m)
    assert {k: v for k, v in seen.items() if len(v) > 1} == {}


def test_docs_references_is_up_to_date():
    # docs/references.md maps each seed's equations to the files that cite them; regenerate it with
    # `python tools/references.py` after adding or moving a citation.
    root = PACKAGE.parent.parent
    p = subprocess.run([sys.executable, "tools/references.py", "--check"], cwd=root, capture_output=True, text=True)
    assert p.returncode == 0, "docs/references.md is stale: run python tools/references.py"
