"""Generate docs/references.md: each seed's equations, tables and figures, and the files that cite them."""
import collections
import pathlib
import re

ROOT = pathlib.Path(".")
SEEDS = {"Pasch": ("Pasch 1984", "K. A. Pasch, *On Drive Systems for High Performance Machines and Design of an Air "
                   "Motor/Particle Brake Actuator*, MIT M.S. thesis, 1984"),
         "Seethaler": ("Seethaler 1993", "R. Seethaler, *A New Contouring Algorithm for the UBC Controller*, UBC "
                       "M.A.Sc. thesis, 1993"),
         "Oei": ("Oei 1996", "I. K. Oei, *Design and Control of Systems for Flexible Assembly*, MIT M.Eng. thesis, 1996")}
AUTHOR = re.compile(r"\b(Pasch|Seethaler|Oei)\b")
ITEM = re.compile(r"\b(eqs?|Tables?|Figs?|appendix)\.?\s+((?:[A-Za-z]?[0-9ivx]+(?:\.[0-9]+)*)(?:\s*[-–]\s*[A-Za-z]?[0-9ivx]+(?:\.[0-9]+)*)?)")
KIND = {"eq": "eq", "eqs": "eq", "Table": "Table", "Tables": "Table", "Fig": "Fig", "Figs": "Fig", "appendix": "appendix"}


def key(item):
    kind, ref = item
    prefix = re.match(r"[A-Za-z]*", ref).group(0)
    nums = [int(x) for x in re.findall(r"\d+", ref)] or [0]
    return (["eq", "Table", "Fig", "appendix"].index(kind), prefix, nums, ref)


def seed_of(ref, kind, before, authors):
    """The seed an equation belongs to: the author named last before it, except that Pasch numbers his
    equations 1-52 (and i1, ii3) while Seethaler and Oei number theirs by chapter (3.9)."""
    who = before[-1] if before else authors[0]
    chaptered = kind == "eq" and "." in ref
    if who == "Pasch" and chaptered:
        others = [a for a in reversed(before) if a != "Pasch"] or [a for a in authors if a != "Pasch"]
        who = others[0] if others else who
    elif who != "Pasch" and kind == "eq" and not chaptered and "Pasch" in authors:
        who = "Pasch"
    return who


def main():
    files = sorted(p for p in list((ROOT / "python/axislab").rglob("*.py")) + list((ROOT / "crates").rglob("*.rs"))
                   if "target" not in p.parts)
    cites = {s: collections.defaultdict(set) for s in SEEDS}
    for f in files:
        text = f.read_text(encoding="utf-8")
        authors = [(m.start(), m.group(1)) for m in AUTHOR.finditer(text)]
        if not authors:
            continue
        names = [a for _, a in authors]
        for m in ITEM.finditer(text):
            before = [a for pos, a in authors if pos < m.start()]
            kind, ref = KIND[m.group(1)], m.group(2).replace("–", "-")
            cites[seed_of(ref, kind, before, names)][(kind, ref)].add(str(f))
        for _, a in authors:
            cites[a].setdefault(("file", ""), set()).add(str(f))
    out = ["# References", "",
           "The three seed theses, and for each the equations, tables, figures and appendices that axislab's code",
           "cites, with the files that cite them. Code and docs cite a seed by author and year with the equation",
           "(`Seethaler 1993, eq 3.9`). Made from the code's own citations by `python tools/references.py`",
           "(a citation belongs to the author named last before it in its file; Pasch numbers his equations",
           "1-52, i1-i17 and ii1-ii3, Seethaler and Oei by chapter); a test checks that it is up to date.", ""]
    for s, (short, full) in SEEDS.items():
        files_citing = sorted(cites[s].pop(("file", ""), set()))
        out += [f"## {short}", "", full + ".", "", "| cited | files |", "|---|---|"]
        for item in sorted(cites[s], key=key):
            fs = ", ".join(f"`{f}`" for f in sorted(cites[s][item]))
            out.append(f"| {item[0]} {item[1]} | {fs} |")
        out += ["", "Every file that cites it: " + ", ".join(f"`{f}`" for f in files_citing) + ".", ""]
    return "\n".join(out).rstrip() + "\n"


if __name__ == "__main__":
    import sys

    text = main()
    if sys.argv[1:] == ["--check"]:
        sys.exit(0 if (ROOT / "docs/references.md").read_text(encoding="utf-8") == text else 1)
    (ROOT / "docs/references.md").write_text(text, encoding="utf-8")
