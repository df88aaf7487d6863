"""Reading the text files axislab is given: one reader for scenarios, CSV tables and G-code programs.

:func:`read_text` accepts UTF-8 with or without a byte-order mark and returns the text with the mark
removed and line ends made ``"\\n"`` (as :func:`open` in text mode does). Anything else is refused with
one :class:`~axislab.InputError` naming the file and what was expected:

- a path that does not exist, a folder, a device or pipe, a file that cannot be read;
- a file larger than :data:`MAX_BYTES`;
- a binary file (one with a NUL byte), or text in UTF-16 or UTF-32;
- bytes that are not UTF-8 (the message gives the line and column of the first one and suggests
  re-saving the file as UTF-8);
- an empty file (nothing but white space), unless the caller's format gives empty a meaning.

Only the standard library is imported, so every command can read its files without numpy.

Examples
--------
>>> import pathlib, tempfile
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "a.csv").write_bytes(b"\\xef\\xbb\\xbfx,y\\r\\n1,2\\r\\n")
>>> read_text(d / "a.csv", "CSV file")
'x,y\\n1,2\\n'
>>> _ = (d / "b.csv").write_bytes("x,y\\n1,caf\\u00e9\\n".encode("latin-1"))
>>> read_text(d / "b.csv", "CSV file", key="table")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
axislab.exceptions.InputError: table = '.../b.csv': expected a CSV file in UTF-8 (line 2, column 6: the byte 0xE9 is not UTF-8; re-save the file as UTF-8)
>>> read_text(d, "CSV file")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
axislab.exceptions.InputError: path = '...': expected a CSV file, not a folder
"""

import os
import stat

from axislab.exceptions import InputError

__all__ = ["read_text", "decode_text", "position", "MAX_BYTES"]

#: The largest file :func:`read_text` reads [bytes]: 64 MiB, far above any scenario, table or
#: part program axislab can simulate in reasonable time, and small enough to hold in memory.
MAX_BYTES = 64 * 2**20

_BOM_UTF8 = b"\xef\xbb\xbf"
_BOMS_OTHER = ((b"\xff\xfe\x00\x00", "UTF-32"), (b"\x00\x00\xfe\xff", "UTF-32"),
               (b"\xff\xfe", "UTF-16"), (b"\xfe\xff", "UTF-16"))


def _size(n):
    return f"{n // 2**20} MiB" if n % 2**20 == 0 else f"{n} bytes"


def _a(what):
    return ("an " if what[:1].lower() in "aeiou" else "a ") + what


def position(data, index):
    """The line and column (both from 1) of byte ``index`` of ``data``, as a text editor counts them.

    Lines end at ``\\n``, ``\\r\\n`` or ``\\r``; columns count characters, the bytes before ``index``
    decoded as UTF-8 (a byte that is not UTF-8 counts as one character).

    Examples
    --------
    >>> position(b"ab\\r\\nc\\xc3\\xa9d", 6)
    (2, 3)
    """
    before = data[:index].decode("utf-8", "replace").replace("\r\n", "\n").replace("\r", "\n")
    line_start = before.rfind("\n") + 1
    return before.count("\n") + 1, len(before) - line_start + 1


def decode_text(data, source, what, *, key="path", error=InputError, allow_empty=False, fallback=None,
                notes=None):
    """The text of the bytes ``data`` read from ``source``, checked as :func:`read_text` does.

    Parameters
    ----------
    data : bytes
        The file's content.
    source : str
        The file's name, for messages.
    what, key, error, allow_empty, fallback, notes
        As for :func:`read_text`.

    Returns
    -------
    str
        The text without a UTF-8 byte-order mark, line ends made ``"\\n"``.

    Examples
    --------
    >>> decode_text(b"\\xef\\xbb\\xbfG1 X1\\r\\n", "p.ngc", "G-code file")
    'G1 X1\\n'
    >>> decode_text(b"G1\\x00X1", "p.ngc", "G-code file", key="program file")
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: program file = 'p.ngc': expected a G-code file as text, not a binary file (a NUL byte at line 1, column 3)
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError(f"data must be bytes, not {type(data).__name__}")
    data = bytes(data)
    if data.startswith(_BOM_UTF8):
        data = data[len(_BOM_UTF8):]
    else:
        for bom, name in _BOMS_OTHER:
            if data.startswith(bom):
                raise error(key, source, f"{_a(what)} in UTF-8 (this one is {name} text: re-save it as UTF-8)")
    nul = data.find(b"\x00")
    if nul >= 0:
        line, col = position(data, nul)
        raise error(key, source, f"{_a(what)} as text, not a binary file (a NUL byte at line {line}, column {col})")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line, col = position(data, e.start)
        if fallback is not None:
            text = data.decode(fallback)
            if notes is not None:
                notes.append(f"read as {fallback}: line {line}, column {col} has the byte 0x{data[e.start]:02X}, "
                             "which is not UTF-8")
            return _finish(text, source, what, key, error, allow_empty)
        raise error(key, source, f"{_a(what)} in UTF-8 (line {line}, column {col}: the byte 0x{data[e.start]:02X} "
                                 "is not UTF-8; re-save the file as UTF-8)") from None
    return _finish(text, source, what, key, error, allow_empty)


def _finish(text, source, what, key, error, allow_empty):
    if not allow_empty and not text.strip():
        raise error(key, source, f"{_a(what)} with something in it (this file is empty)")
    return text.replace("\r\n", "\n").replace("\r", "\n")


def read_text(path, what, *, key="path", error=InputError, allow_empty=False, fallback=None, notes=None):
    """The text of the UTF-8 file at ``path`` (with or without a byte-order mark), or one clear error.

    Parameters
    ----------
    path : str or os.PathLike
        The file, named in messages as given.
    what : str
        What the file should be, e.g. ``"TOML file"`` or ``"G-code file"``: messages read
        ``key = 'path': expected an existing TOML file``, ``... expected a TOML file, not a folder``.
    key : str
        The key messages name (the option or scenario key that gave the path).
    error : type
        The :class:`~axislab.InputError` subclass to raise (e.g. :class:`~axislab.ScenarioError`).
    allow_empty : bool
        Return ``""`` (or the white space) for an empty file instead of refusing it, for a format
        that gives empty a meaning of its own.
    fallback : str, optional
        An encoding (e.g. ``"latin-1"``) to decode a file that is not UTF-8 with, instead of refusing it.
    notes : list, optional
        Where to append a note saying that ``fallback`` was used, and the first byte that needed it.

    Returns
    -------
    str
        The text without the byte-order mark, line ends ``\\r\\n`` and ``\\r`` made ``\\n``.

    Raises
    ------
    InputError
        (or ``error``) For a missing, unreadable, too large, binary, non-UTF-8 or empty file, a folder,
        a device or a pipe; the message names the file, and the line and column of a bad byte.
    TypeError
        If ``path`` is not a path.

    Examples
    --------
    >>> read_text("no-such.toml", "TOML file", key="scenario")
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: scenario = 'no-such.toml': expected an existing TOML file
    """
    if isinstance(path, int) or not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError(f"{key} must be a path (str or os.PathLike), not {type(path).__name__}")
    name = os.fspath(path)
    shown = os.fsdecode(name)
    try:
        st = os.stat(name)
    except (FileNotFoundError, NotADirectoryError):
        raise error(key, shown, f"an existing {what}") from None
    except ValueError:  # an embedded NUL character
        raise error(key, shown, f"the name of {_a(what)} (without NUL characters)") from None
    except OSError as e:
        raise error(key, shown, f"a readable {what} ({e.strerror or e})") from None
    if stat.S_ISDIR(st.st_mode):
        raise error(key, shown, f"{_a(what)}, not a folder")
    if not stat.S_ISREG(st.st_mode):
        raise error(key, shown, f"{_a(what)} (a regular file, not a device, pipe or socket)")
    if st.st_size > MAX_BYTES:
        raise error(key, shown, f"{_a(what)} of at most {_size(MAX_BYTES)} (this one has {st.st_size} bytes)")
    try:
        with open(name, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as e:
        raise error(key, shown, f"a readable {what} ({e.strerror or e})") from None
    if len(data) > MAX_BYTES:  # grew since stat
        raise error(key, shown, f"{_a(what)} of at most {_size(MAX_BYTES)}")
    return decode_text(data, shown, what, key=key, error=error, allow_empty=allow_empty, fallback=fallback,
                       notes=notes)
