"""Reading one line of an NGC program into a :class:`Block`, as LinuxCNC reads it.

Outside comments, case and white space do not matter (``X 1 0`` is ``X10``). ``( ... )`` is a comment
(``(MSG,`` ``(DEBUG,`` ``(PRINT,`` are kept as messages); ``;`` comments to the end of the line. A ``/``
first marks a block that block delete skips, ``N`` (first) numbers it, ``O`` (first) makes it an O-word
command. Every other word is a letter and a value: a number, a ``#`` parameter, an ``[expression]`` or a
function such as ``SIN[30]``; ``#n=value`` assigns. Values are compiled, not evaluated: the interpreter
evaluates them when it executes the block, so a loop's body is read once.
"""

from axislab.contour.ngc.expressions import (FUNCTIONS, Const, SyntaxProblem, read_expression, read_parameter,
                                             read_value)

#: O-word keywords, longest first so that "endsub" is not read as "end" + ...
O_KEYWORDS = ("endrepeat", "endwhile", "continue", "elseif", "endsub", "repeat", "return", "endif", "break",
              "while", "call", "else", "sub", "if", "do")
_MESSAGE_KINDS = ("msg", "debug", "print")
_WORD_CHARS = frozenset("abcdefghijklmnopqrstuvwxyz@^$")


class Block:
    """One line, read: its words and assignments compiled, nothing evaluated yet.

    Attributes
    ----------
    line : int
        1-based line number in the file.
    raw : str
        The line as written (for columns in messages).
    sig : str
        Its significant characters: outside comments, lower case, no white space.
    delete : bool
        The line starts with ``/`` (block delete).
    number : int or None
        The N word.
    oword : tuple or None
        ``(name, keyword, arguments, index)`` of an O-word command; ``arguments`` a list of compiled values.
    words : list of tuple
        ``(letter, value, index, text)``: the letter (lower case), its compiled value, its index in ``sig``
        and the word as written upper-cased (``"G1"``, ``"X[#1+2]"``).
    assigns : list of tuple
        ``(ParameterRef, value, index)`` for each ``#...=value``.
    comments : list of tuple
        ``(kind, text)`` for each ``(MSG,...)``, ``(DEBUG,...)``, ``(PRINT,...)``.
    percent : bool
        The line is a lone ``%``.
    """

    __slots__ = ("line", "raw", "sig", "delete", "number", "oword", "words", "assigns", "comments", "percent",
                 "_cols")

    def __init__(self, line, raw):
        self.line, self.raw = line, raw
        self.sig, self.delete, self.number, self.oword = "", False, None, None
        self.words, self.assigns, self.comments, self.percent = [], [], [], False
        self._cols = None

    def column(self, index):
        """The 1-based column in ``raw`` of significant character ``index`` (the end of line past the last)."""
        if self._cols is None:
            if len(self.raw) == len(self.sig):
                return index + 1           # no spaces, no comments: the columns are the indices
            if "(" in self.raw or ";" in self.raw:
                self._cols = _scan(self.raw, None, self.line)[1]
            else:
                # Only white space to skip: walk the chunks between it (a few per line), not the characters.
                raw, pos, seen = self.raw, 0, 0
                for chunk in raw.split():
                    pos = raw.find(chunk, pos)
                    if index < seen + len(chunk):
                        return pos + index - seen + 1
                    seen += len(chunk)
                    pos += len(chunk)
                return pos + 1
        cols = self._cols
        if index < len(cols):
            return cols[index]
        return (cols[-1] + 1) if cols else 1


#: Deepest nesting of [ ] in an expression: the reader recurses once a level, and a program has no use
#: for more.
MAX_NESTING = 100


class LineError(Exception):
    """A syntax error at a column of a line (the interpreter adds the source)."""

    def __init__(self, column, word, problem, expected):
        super().__init__(problem)
        self.column, self.word, self.problem, self.expected = column, word, problem, expected


def _scan(raw, comments, ln):
    """Significant characters of ``raw`` (lower case) and their columns; comment texts into ``comments``."""
    out, cols, i, n = [], [], 0, len(raw)
    while i < n:
        c = raw[i]
        if c == ";":
            break
        if c == "(":
            close, inner = raw.find(")", i + 1), raw.find("(", i + 1)
            if close < 0:
                raise LineError(i + 1, "(", "comment never closed", "a ) on the same line")
            if 0 <= inner < close:
                raise LineError(inner + 1, "(", "comment inside a comment", "a ) before another (")
            if comments is not None:
                comments.append(raw[i + 1:close])
            i = close + 1
            continue
        if c == ")":
            raise LineError(i + 1, ")", "no comment to close", "a ( before it")
        if not c.isspace():
            out.append(c.lower())
            cols.append(i + 1)
        i += 1
    return "".join(out), cols


def _message(text):
    """``(kind, text)`` for a MSG/DEBUG/PRINT comment, else None. The keyword may have spaces before it."""
    t = text.lstrip()
    low = t[:6].lower()
    for kind in _MESSAGE_KINDS:
        if low.startswith(kind + ","):
            return kind.upper(), t[len(kind) + 1:].strip()
    return None


def _word_text(letter, sig, i, j):
    return letter.upper() + sig[i + 1:j].upper()


def read_block(raw, ln):
    """Read line ``ln`` (text ``raw``) into a :class:`Block`; raise :class:`LineError` if it cannot be read."""
    b = Block(ln, raw)
    if "(" in raw or ")" in raw or ";" in raw:
        texts = []
        sig, b._cols = _scan(raw, texts, ln)
        for t in texts:
            m = _message(t)
            if m:
                b.comments.append(m)
    else:
        sig = "".join(raw.split()).lower()
    b.sig = sig
    if not sig:
        return b
    if "%" in sig:
        if sig != "%":
            raise LineError(b.column(sig.index("%")), "%", "not alone on its line", "% alone on a line")
        b.percent = True
        return b
    i = 0
    if sig[0] == "/":
        b.delete = True
        i = 1
    if "[" in sig:
        depth = deepest = 0
        for k, c in enumerate(sig):
            depth += (c == "[") - (c == "]")
            if depth > MAX_NESTING:
                raise LineError(b.column(k), "[", f"brackets nested more than {MAX_NESTING} deep",
                                f"an expression of at most {MAX_NESTING} nested [ ]")
    try:
        _read_words(b, sig, i)
    except SyntaxProblem as e:
        raise _line_error(b, e) from None
    return b


def _line_error(b, e):
    word = getattr(e, "word", None)
    if word is None:
        end = e.end if e.end is not None else e.index + 1
        word = b.sig[e.index:max(end, e.index + 1)].upper()
        start = e.index
    else:
        start = e.word_index
    return LineError(b.column(start), word, e.problem, e.expected)


def _problem(index, word, problem, expected):
    e = SyntaxProblem(index, problem, expected)
    e.word, e.word_index = word, index
    return e


def _read_words(b, s, i):
    n = len(s)
    first = True
    while i < n:
        c = s[i]
        if c == "#":
            ref, j = read_parameter(s, i)
            if j >= n or s[j] != "=":
                raise _problem(i, s[i:j].upper(), "parameter reference without an assignment",
                               f"{s[i:j].upper()}=value (a parameter outside a value is an assignment)")
            value, k = read_value(s, j + 1)
            b.assigns.append((ref, value, i))
            i, first = k, False
            continue
        if c not in _WORD_CHARS:
            raise _problem(i, c.upper() if c.isalpha() else c, "not a word",
                           "a word: a letter followed by a number, #parameter or [expression]")
        if c == "o":
            if not first or b.words or b.assigns:
                raise _problem(i, "O", "O-word after other words", "an O-word command alone on its line (after N)")
            _read_oword(b, s, i)
            return
        j = i + 1
        if j >= n or (s[j].isalpha() and not _function_at(s, j)):
            raise _problem(i, c.upper(), "missing number", "a number such as 1, -2.5 or .5 after the letter")
        try:
            value, j = read_value(s, j)
        except SyntaxProblem as e:
            if e.index == i + 1 and e.problem in ("missing number", "malformed number"):
                raise _problem(i, _word_text(c, s, i, e.end or j), e.problem,
                               "a number such as 1, -2.5 or .5 after the letter") from None
            if e.index == i + 1 and e.problem == "number out of range":
                raise _problem(i, _word_text(c, s, i, e.end), e.problem, e.expected) from None
            raise
        if c == "n":
            text = _word_text(c, s, i, j)
            if not first:
                raise _problem(i, text, "line number after other words", "N only as the first word")
            if not isinstance(value, Const) or value.value != int(value.value) or value.value < 0:
                raise _problem(i, text, "not a whole number", "a line number such as N10")
            b.number = int(value.value)
            i = j
            continue
        b.words.append((c, value, i, _word_text(c, s, i, j)))
        i, first = j, False


def _function_at(s, j):
    return any(s.startswith(f + "[", j) for f in FUNCTIONS)


def _read_oword(b, s, i):
    j = i + 1
    if j < len(s) and s[j] == "<":
        k = s.find(">", j)
        if k < 0:
            raise _problem(i, s[i:].upper(), "O-word name never closed", "o<name> with a closing >")
        name = s[j + 1:k]
        j = k + 1
    else:
        k = j
        while k < len(s) and s[k].isdigit():
            k += 1
        if k == j:
            raise _problem(i, s[i:k + 1].upper(), "O-word without a name or number", "o<name> or o123")
        name = str(int(s[j:k]))
        j = k
    for kw in O_KEYWORDS:
        if s.startswith(kw, j):
            break
    else:
        raise _problem(i, s[i:].upper(), "O-word without a keyword",
                       "one of sub endsub call return if elseif else endif while endwhile do repeat "
                       "endrepeat break continue after the O-word")
    j += len(kw)
    args = []
    while j < len(s) and s[j] == "[":
        f, j = read_expression(s, j)
        args.append(f)
    if j < len(s):
        raise _problem(j, s[j:].upper(), f"unexpected text after o{name} {kw}",
                       "only [expressions] (arguments, conditions, values) after an O-word command")
    b.oword = (name, kw, args, i)
