"""Files and folders given to axislab: encodings, binary files, folders, empty files, deep nesting, bad CSV.

Every reader goes through :func:`axislab.textfile.read_text`: TOML scenarios (``axislab.scenario.load``
and ``axislab contour``), the frequency-response CSV (``axislab design identify``), a user motor
catalogue (``[catalogue] file`` of ``axislab size``), a B-H curve CSV and a G-code program (a
``kind = "gcode"`` path of a contour scenario). A UTF-8 byte-order mark changes nothing; anything that
is not UTF-8 text is one ``InputError`` (exit code 2, one line, no traceback) naming the file.
"""

import codecs
import json
import pathlib

import pytest

from axislab import scenario, textfile
from axislab.cli import main
from axislab.contour import gcode
from axislab.exceptions import InputError, ScenarioError
from axislab.identify import read_frequency_response_csv
from axislab.magnet.bh import load_curves
from axislab.sizing.catalogue import load_catalogue

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
BOM = codecs.BOM_UTF8

# -- the files of each format, as bytes

CONTOUR = (EXAMPLES / "ubc-corner-500rpm.toml").read_bytes()
RESPONSE = b"# measured\nfrequency_rad_s,magnitude,phase_deg\n1,2,-10\n2,1.5,-20\n4,0.5,-45\n"
CATALOGUE = (b"# mine\nmodel,peak_torque_Nm,rotor_inertia_kgm2,max_speed_rpm\n"
             b"A,20,2e-4,6000\nB,40,6e-4,4000\n")
BH = b"# mine\nmaterial,B_T,H_Apm\nsoft,0,0\nsoft,1.0,100\nsoft,1.8,10000\n"
PROGRAM = (EXAMPLES / "gcode" / "corner.ngc").read_bytes()
SIZING = b"""title = "t"
[load]
mass = "60 lb"
[move]
distance = "0.5 m"
acceleration = "2.5 g"
speed = "2 m/s"
dwell = "0.2 s"
[catalogue]
file = "m.csv"
"""


def gcode_scenario(program="prog.ngc"):
    """A contour scenario of the thesis's axes on one G-code path (examples/ubc-gcode.toml, cut down)."""
    text = (EXAMPLES / "ubc-gcode.toml").read_text()
    head = text[:text.index("[[path]]")]
    return (head + f'[[path]]\nkind = "gcode"\nfile = "{program}"\nblu_per_mm = 533\n\n'
            '[[strategy]]\nkind = "simple_servo"\n').encode()


def one_error(capsys, argv):
    """Run the CLI; it must exit 2 with one line on stderr and no traceback. Returns that line."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("axislab: error:") and len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    return err


# Bad bytes every format refuses alike: (name, transform of good bytes, words the message must contain).
LATIN1 = ("latin-1", lambda good: b"# caf\xe9\n" + good, ["UTF-8", "line 1, column 6", "0xE9", "re-save"])
BAD_BYTES = [
    LATIN1,
    ("latin-1 after a BOM", lambda good: BOM + b"# caf\xe9\n" + good, ["UTF-8", "line 1, column 6"]),
    ("latin-1 on line 3", lambda good: b"# one\r\n# two\r\n#\xe9\n" + good, ["UTF-8", "line 3, column 2"]),
    ("NUL bytes", lambda good: b"# x\n\x00\x00\x00" + good, ["binary", "NUL", "line 2, column 1"]),
    ("UTF-16", lambda good: codecs.BOM_UTF16_LE + good.decode().encode("utf-16-le"), ["UTF-16", "re-save"]),
    ("empty", lambda good: b"", ["empty"]),
    ("blank", lambda good: b"\n  \r\n\t\n", ["empty"]),
    ("only a BOM", lambda good: BOM, ["empty"]),
]


# -- the common reader

def test_read_text_strips_the_bom_and_normalises_line_ends(tmp_path):
    p = tmp_path / "a.txt"
    p.write_bytes(BOM + "x = 1\r\ny = 'é'\rz\n".encode())
    assert textfile.read_text(p, "file") == "x = 1\ny = 'é'\nz\n"


def test_position_counts_characters_not_bytes():
    # "é" is two bytes but one column; a \r\n ends one line, as does a lone \r
    assert textfile.position("é\r\nab\rcé!".encode(), len("é\r\nab\rcé".encode())) == (3, 3)


@pytest.mark.parametrize("name,make,words", BAD_BYTES, ids=[b[0] for b in BAD_BYTES])
def test_read_text_refuses(tmp_path, name, make, words):
    p = tmp_path / "f.txt"
    p.write_bytes(make(b"good\n"))
    with pytest.raises(InputError) as e:
        textfile.read_text(p, "text file", key="where")
    assert e.value.key == "where" and e.value.value == str(p)
    for w in words:
        assert w in str(e.value)


def test_read_text_empty_allowed_when_asked(tmp_path):
    p = tmp_path / "f.txt"
    p.write_bytes(BOM + b"\r\n")
    assert textfile.read_text(p, "text file", allow_empty=True) == "\n"


def test_read_text_folder_missing_device_and_type(tmp_path):
    with pytest.raises(InputError, match="not a folder"):
        textfile.read_text(tmp_path, "CSV file")
    with pytest.raises(InputError, match="an existing CSV file"):
        textfile.read_text(tmp_path / "none.csv", "CSV file")
    with pytest.raises(InputError, match="an existing CSV file"):  # a path through a file
        (tmp_path / "f").write_text("x")
        textfile.read_text(tmp_path / "f" / "g.csv", "CSV file")
    with pytest.raises(InputError, match="NUL"):
        textfile.read_text("a\0b", "CSV file")
    if pathlib.Path("/dev/null").exists():
        with pytest.raises(InputError, match="regular file"):
            textfile.read_text("/dev/null", "CSV file")
    with pytest.raises(TypeError):
        textfile.read_text(3, "CSV file")  # would open file descriptor 3
    with pytest.raises(TypeError):
        textfile.read_text(None, "CSV file")


def test_read_text_refuses_a_file_beyond_the_budget(tmp_path, monkeypatch):
    monkeypatch.setattr(textfile, "MAX_BYTES", 10)
    p = tmp_path / "big.csv"
    p.write_bytes(b"x" * 11)
    with pytest.raises(InputError, match="at most 10 bytes .this one has 11"):
        textfile.read_text(p, "CSV file")


# -- TOML scenarios: axislab.scenario.load and axislab contour

def test_toml_bom_gives_the_same_run(tmp_path, capsys, monkeypatch):
    outs = []
    for name, data in (("plain", CONTOUR), ("bom", BOM + CONTOUR), ("crlf", BOM + CONTOUR.replace(b"\n", b"\r\n"))):
        d = tmp_path / name
        d.mkdir()
        (d / "s.toml").write_bytes(data)
        monkeypatch.chdir(d)  # the same relative name, so the JSON envelopes can be compared whole
        assert main(["contour", "s.toml", "--json"]) == 0
        outs.append(json.loads(capsys.readouterr().out))
    assert outs[0] == outs[1] == outs[2]
    assert scenario.load(tmp_path / "bom" / "s.toml") == scenario.load(tmp_path / "plain" / "s.toml")


TOML_BAD = BAD_BYTES + [
    ("deep arrays", lambda good: b"a = " + b"[" * 10000 + b"]" * 10000 + b"\n", ["nested at most 32", "10000 deep"]),
    ("deep inline tables", lambda good: b"a = " + b"{b = " * 5000 + b"1" + b"}" * 5000, ["nested at most 32"]),
    ("33 nested arrays", lambda good: b"a = " + b"[" * 33 + b"]" * 33, ["nested at most 32", "33 deep"]),
    ("a long dotted key", lambda good: b"a" + b".a" * 10000 + b" = 1\n", ["nested at most 32", "10001 parts"]),
    ("a long table header", lambda good: b"[" + b".".join([b"t"] * 40) + b"]\n", ["nested at most 32", "40 parts"]),
    ("a syntax error", lambda good: b'title = "x"\n\na = \n', ["valid TOML", "line 3, column 5"]),
    ("an integer of 5000 digits", lambda good: b"a = 1" + b"0" * 5000 + b"\n", ["valid TOML numbers", "4300"]),
    ("only comments", lambda good: b"# nothing\n\n# here\n", ["at least one key", "only comments"]),
]


@pytest.mark.parametrize("name,make,words", TOML_BAD, ids=[b[0] for b in TOML_BAD])
def test_toml_refused_by_load_and_by_the_cli(tmp_path, capsys, name, make, words):
    p = tmp_path / "s.toml"
    p.write_bytes(make(CONTOUR))
    with pytest.raises(ScenarioError) as e:
        scenario.load(p)
    assert e.value.key == "scenario" and str(p) in str(e.value)
    for w in words:
        assert w in str(e.value)
    err = one_error(capsys, ["contour", str(p), "--out", str(tmp_path / "out")])
    assert str(p) in err and all(w in err for w in words)
    assert not (tmp_path / "out").exists()


def test_toml_recursion_error_is_an_input_error(tmp_path, monkeypatch):
    # the nesting scan refuses this first; without it, tomllib's RecursionError is still caught
    monkeypatch.setattr(scenario, "_nesting", lambda text: (0, 1))
    p = tmp_path / "s.toml"
    p.write_text("a = " + "[" * 10000 + "]" * 10000)
    with pytest.raises(ScenarioError, match="nested at most 32"):
        scenario.load(p)


def test_toml_nesting_at_the_limit_is_read(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text("a = " + "[" * 32 + "]" * 32 + '\ns = "[[[[ a.b.c.d ]]]] # not nesting"\n')
    assert scenario.load(p)["s"] == "[[[[ a.b.c.d ]]]] # not nesting"


def test_toml_folder_and_missing(tmp_path, capsys):
    (tmp_path / "d.toml").mkdir()
    err = one_error(capsys, ["contour", str(tmp_path / "d.toml")])
    assert "a TOML file, not a folder" in err
    err = one_error(capsys, ["contour", str(tmp_path / "none.toml")])
    assert "an existing TOML file" in err


@pytest.mark.parametrize("old,new,words", [
    ('master_period = "16 ms"', "master_period = 1" + "0" * 400, ["machine.master_period", "401 digits", "finite"]),
    ('master_period = "16 ms"', "master_period = -1" + "0" * 400, ["machine.master_period", "finite"]),
    ('master_period = "16 ms"', "master_period = 1e400", ["machine.master_period", "finite"]),
    ('master_period = "16 ms"', 'master_period = "1e400 ms"', ["machine.master_period", "float range"]),
    ('master_period = "16 ms"', 'master_period = "9**9**9 ms"', ["machine.master_period", "column 2"]),
    ('master_period = "16 ms"', 'master_period = nan', ["machine.master_period", "finite"]),
    ("substeps = 3", "substeps = 1" + "0" * 30, ["machine.substeps", "2**63"]),
    ("zeta = 1.0", "zeta = nan", ["zeta", "finite"]),
    ("zeta = 1.0", "zeta = inf", ["zeta", "finite"]),
    ("zeta = 1.0", "zeta = 1" + "0" * 400, ["zeta", "finite"]),
])
def test_numbers_beyond_float_range_in_a_scenario(tmp_path, capsys, old, new, words):
    text = CONTOUR.decode()
    assert old in text
    p = tmp_path / "s.toml"
    p.write_text(text.replace(old, new, 1))
    err = one_error(capsys, ["contour", str(p)])
    for w in words:
        assert w in err


# -- the frequency-response CSV: axislab design identify FILE

def identify_json(capsys, path):
    assert main(["design", "identify", str(path), "--real-poles", "1", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_response_csv_bom_gives_the_same_fit(tmp_path, capsys, monkeypatch):
    arrays, outs = [], []
    for name, data in (("plain", RESPONSE), ("bom", BOM + RESPONSE), ("crlf", BOM + RESPONSE.replace(b"\n", b"\r\n"))):
        d = tmp_path / name
        d.mkdir()
        (d / "r.csv").write_bytes(data)
        arrays.append([a.tolist() for a in read_frequency_response_csv(d / "r.csv")])
        monkeypatch.chdir(d)
        outs.append(identify_json(capsys, "r.csv"))
    assert arrays[0] == arrays[1] == arrays[2] == [[1, 2, 4], [2, 1.5, 0.5], [-10, -20, -45]]
    assert outs[0] == outs[1] == outs[2]


CSV_HEADER = b"frequency_rad_s,magnitude,phase_deg"
RESPONSE_BAD = BAD_BYTES + [
    ("a column twice", lambda good: CSV_HEADER + b",magnitude\n1,2,3,4\n",
     ["line 1, column 4", "named once", "column 2"]),
    ("an ignored column twice", lambda good: CSV_HEADER + b",note,note\n1,2,3,a,b\n",
     ["line 1, column 5", "named once"]),
    ("NaN", lambda good: CSV_HEADER + b"\n1,2,3\n2,NaN,4\n", ["line 3, column 2 (magnitude)", "finite"]),
    ("inf", lambda good: CSV_HEADER + b"\n1,2,-inf\n", ["line 2, column 3 (phase_deg)", "finite"]),
    ("1e400", lambda good: CSV_HEADER + b"\n1,2,1e400\n", ["line 2, column 3 (phase_deg)", "finite"]),
    ("a word", lambda good: CSV_HEADER + b"\n1,2,three\n", ["line 2, column 3 (phase_deg)", "a number"]),
    ("underscores", lambda good: CSV_HEADER + b"\n1_0,2,3\n", ["line 2, column 1 (frequency_rad_s)", "a number"]),
    ("an empty cell", lambda good: CSV_HEADER + b"\n1,,3\n", ["line 2, column 2 (magnitude)", "a number"]),
    ("7000 dB", lambda good: b"frequency_rad_s,magnitude_db,phase_deg\n1,7000,3\n", ["line 2, column 2", "6000 dB"]),
    ("no data rows", lambda good: b"# c\n" + CSV_HEADER + b"\n\n", ["line 3", "at least one data row"]),
    ("a missing column", lambda good: b"frequency_rad_s,magnitude\n1,2\n", ["line 1", "phase_deg"]),
    ("only comments", lambda good: b"# a\n# b\n", ["line 1", "only comments"]),
]


@pytest.mark.parametrize("name,make,words", RESPONSE_BAD, ids=[b[0] for b in RESPONSE_BAD])
def test_response_csv_refused(tmp_path, capsys, name, make, words):
    p = tmp_path / "r.csv"
    p.write_bytes(make(RESPONSE))
    with pytest.raises(InputError) as e:
        read_frequency_response_csv(p)
    assert str(p) in str(e.value)
    # the file's own faults name it as the key; "empty" in read_text's words, or "an empty file" as the value
    for w in words:
        assert w in str(e.value)
    err = one_error(capsys, ["design", "identify", str(p), "--real-poles", "1"])
    assert all(w in err for w in words)


def test_response_csv_folder(tmp_path, capsys):
    err = one_error(capsys, ["design", "identify", str(tmp_path), "--real-poles", "1"])
    assert "not a folder" in err and str(tmp_path) in err


# -- a user motor catalogue: [catalogue] file of axislab size

def size_json(capsys, path, folder):
    """The JSON of ``axislab size``, the catalogue's absolute path (in ``folder``) made "DIR"."""
    assert main(["size", str(path), "--json"]) in (0, 3)
    return json.loads(capsys.readouterr().out.replace(json.dumps(str(folder))[1:-1], "DIR"))


def test_catalogue_bom_gives_the_same_ranking(tmp_path, capsys, monkeypatch):
    outs, names = [], []
    for name, data in (("plain", CATALOGUE), ("bom", BOM + CATALOGUE),
                       ("crlf", BOM + CATALOGUE.replace(b"\n", b"\r\n"))):
        d = tmp_path / name
        d.mkdir()
        (d / "m.csv").write_bytes(data)
        (d / "axis.toml").write_bytes(SIZING)
        names.append([(m.name, m.peak_torque, m.rotor_inertia, m.max_speed) for m in load_catalogue(d / "m.csv")])
        monkeypatch.chdir(d)
        outs.append(size_json(capsys, "axis.toml", d))
    assert names[0] == names[1] == names[2] and [n[0] for n in names[0]] == ["A", "B"]
    assert outs[0] == outs[1] == outs[2]


CAT_HEADER = b"model,peak_torque_Nm,rotor_inertia_kgm2,max_speed_rpm"
CATALOGUE_BAD = BAD_BYTES + [
    ("a column twice", lambda good: CAT_HEADER + b",model\nA,1,1e-5,3000,B\n",
     [":1: column 5", "named once", "column 1"]),
    ("NaN", lambda good: b"# c\n" + CAT_HEADER + b"\nA,nan,1e-5,3000\n", [":3: peak_torque_Nm (column 2)", "finite"]),
    ("inf", lambda good: CAT_HEADER + b"\nA,1,inf,3000\n", [":2: rotor_inertia_kgm2 (column 3)", "finite"]),
    ("1e400", lambda good: CAT_HEADER + b"\nA,1,1e-5,1e400\n", [":2: max_speed_rpm (column 4)", "finite"]),
    ("a NaN in a curve", lambda good: CAT_HEADER + b",curve_speed_rpm,curve_torque_Nm\nA,1,1e-5,3000,0;nan,1;1\n",
     [":2: curve_speed_rpm (column 5)", "numbers separated by ';'"]),
    ("no motor rows", lambda good: b"# c\n" + CAT_HEADER + b"\n", ["at least one complete motor"]),
    ("only comments", lambda good: b"# a\n\n# b\n", ["only comments", "a header line"]),
]


@pytest.mark.parametrize("name,make,words", CATALOGUE_BAD, ids=[b[0] for b in CATALOGUE_BAD])
def test_catalogue_refused(tmp_path, capsys, name, make, words):
    p = tmp_path / "m.csv"
    p.write_bytes(make(CATALOGUE))
    with pytest.raises(InputError) as e:
        load_catalogue(p)
    assert str(p) in str(e.value)
    for w in words:
        assert w in str(e.value)
    (tmp_path / "axis.toml").write_bytes(SIZING)
    err = one_error(capsys, ["size", str(tmp_path / "axis.toml")])
    assert all(w in err for w in words)


def test_catalogue_folder(tmp_path, capsys):
    (tmp_path / "m.csv").mkdir()
    (tmp_path / "axis.toml").write_bytes(SIZING)
    err = one_error(capsys, ["size", str(tmp_path / "axis.toml")])
    assert "not a folder" in err and "m.csv" in err


# -- a B-H curve CSV: axislab.magnet.load_curves

BH_BAD = BAD_BYTES + [
    ("a column twice", lambda good: b"material,B_T,H_Apm,B_T\nsoft,0,0,1\n", ["row 1, column 4", "named once"]),
    ("NaN", lambda good: b"# c\nmaterial,B_T,H_Apm\nsoft,0,0\nsoft,nan,100\n", ["row 4, column 2 (B_T)", "finite"]),
    ("a short row", lambda good: b"material,B_T,H_Apm\nsoft,0\n", ["row 2", "3 cells"]),
    ("only comments", lambda good: b"# a\n", ["only comments"]),
]


@pytest.mark.parametrize("name,make,words", BH_BAD, ids=[b[0] for b in BH_BAD])
def test_bh_csv_refused(tmp_path, name, make, words):
    p = tmp_path / "bh.csv"
    p.write_bytes(make(BH))
    with pytest.raises(InputError) as e:
        load_curves(p)
    assert str(p) in str(e.value)
    for w in words:
        assert w in str(e.value)


def test_bh_csv_bom_same_curves(tmp_path):
    (tmp_path / "a.csv").write_bytes(BH)
    (tmp_path / "b.csv").write_bytes(BOM + BH.replace(b"\n", b"\r\n"))
    assert load_curves(tmp_path / "a.csv") == load_curves(tmp_path / "b.csv")
    with pytest.raises(InputError, match="not a folder"):
        load_curves(tmp_path)


# -- a G-code program: a kind = "gcode" path of axislab contour

def test_gcode_bom_gives_the_same_run(tmp_path, capsys, monkeypatch):
    outs = []
    for name, data in (("plain", PROGRAM), ("bom", BOM + PROGRAM), ("crlf", BOM + PROGRAM.replace(b"\n", b"\r\n"))):
        d = tmp_path / name
        d.mkdir()
        (d / "prog.ngc").write_bytes(data)
        (d / "s.toml").write_bytes(gcode_scenario())
        assert gcode.read(d / "prog.ngc").moves == gcode.read(EXAMPLES / "gcode" / "corner.ngc").moves
        monkeypatch.chdir(d)
        assert main(["contour", "s.toml", "--json"]) == 0
        outs.append(json.loads(capsys.readouterr().out))
    assert outs[0] == outs[1] == outs[2]


# G-code in latin-1 is read, with a note (issue 12; tests/test_ngc_reader.py), so only the other bad bytes.
GCODE_BAD_BYTES = [b for b in BAD_BYTES if not b[0].startswith("latin-1")]


@pytest.mark.parametrize("name,make,words", GCODE_BAD_BYTES, ids=[b[0] for b in GCODE_BAD_BYTES])
def test_gcode_refused_by_read_and_by_the_cli(tmp_path, capsys, name, make, words):
    p = tmp_path / "prog.ngc"
    p.write_bytes(make(PROGRAM))
    with pytest.raises(InputError) as e:
        gcode.read(p)
    assert e.value.key == "program file" and str(p) in str(e.value)
    for w in words:
        assert w in str(e.value)
    (tmp_path / "s.toml").write_bytes(gcode_scenario())
    err = one_error(capsys, ["contour", str(tmp_path / "s.toml")])
    assert "prog.ngc" in err and all(w in err for w in words)


def test_gcode_folder_and_missing(tmp_path, capsys):
    (tmp_path / "prog.ngc").mkdir()
    (tmp_path / "s.toml").write_bytes(gcode_scenario())
    err = one_error(capsys, ["contour", str(tmp_path / "s.toml")])
    assert "G-code file, not a folder" in err
    (tmp_path / "t.toml").write_bytes(gcode_scenario("none.ngc"))
    err = one_error(capsys, ["contour", str(tmp_path / "t.toml")])
    assert "none.ngc" in err
