"""NGC values: numbers, parameter references, ``[expressions]`` and unary functions, compiled to closures.

A value is read once from a block's significant characters (lower case, no spaces) and compiled into a
function of the parameter store, so a loop body is parsed once and evaluated each time round. The
operators, their precedence and the functions are LinuxCNC's (G-code reference, "Expressions"; its
``interp_execute.cc``): ``**`` binds tightest, then ``* / MOD``, ``+ -``, ``EQ NE GT GE LT LE``, and
``AND OR XOR`` loosest; operators of equal precedence associate to the left (``2**3**2`` is 64). Angles
are in degrees. ``EQ``/``NE`` compare within 1e-6, ``MOD`` is never negative, and a logical operator takes
any non-zero value as true and gives 1.0 or 0.0.
"""

import math

#: LinuxCNC's TOLERANCE_EQUAL: two numbers compare EQ if they differ by less than this.
TOLERANCE_EQUAL = 1e-6

_BINARY = {"**": 6, "*": 5, "/": 5, "mod": 5, "+": 4, "-": 4,
           "eq": 3, "ne": 3, "gt": 3, "ge": 3, "lt": 3, "le": 3, "and": 2, "or": 2, "xor": 2}
# Longest first, so that "**" is not read as "*" and "ge" not cut short.
_OPERATORS = sorted(_BINARY, key=len, reverse=True)
FUNCTIONS = ("abs", "acos", "asin", "atan", "cos", "exp", "exists", "fix", "fup", "ln", "round", "sin",
             "sqrt", "tan")
_FUNCTIONS_LONGEST = sorted(FUNCTIONS, key=len, reverse=True)
_DIGITS = frozenset("0123456789.")


class SyntaxProblem(Exception):
    """A value that cannot be read: ``index`` into the significant characters, the problem, what was expected."""

    def __init__(self, index, problem, expected, end=None):
        super().__init__(problem)
        self.index, self.problem, self.expected, self.end = index, problem, expected, end


class EvalProblem(Exception):
    """A value that cannot be computed (division by zero, an undefined parameter, ...)."""

    def __init__(self, problem, expected):
        super().__init__(problem)
        self.problem, self.expected = problem, expected


def _deg(f):
    return lambda x: f(math.radians(x))


def _checked(name, f, ok, expected):
    def g(x):
        if not ok(x):
            raise EvalProblem(f"{name.upper()}[{x:.6g}] is undefined", expected)
        return f(x)
    return g


def _round(x):
    # LinuxCNC rounds half away from zero (interp_execute.cc: (int)(x +- 0.5)).
    return float(math.floor(x + 0.5)) if x >= 0 else -float(math.floor(-x + 0.5))


_UNARY = {
    "abs": abs,
    "acos": _checked("acos", lambda x: math.degrees(math.acos(x)), lambda x: -1 <= x <= 1,
                     "an argument of ACOS between -1 and 1"),
    "asin": _checked("asin", lambda x: math.degrees(math.asin(x)), lambda x: -1 <= x <= 1,
                     "an argument of ASIN between -1 and 1"),
    "cos": _deg(math.cos), "sin": _deg(math.sin), "tan": _deg(math.tan),
    "exp": _checked("exp", math.exp, lambda x: x < 709.0, "an argument of EXP below 709"),
    "fix": lambda x: float(math.floor(x)), "fup": lambda x: float(math.ceil(x)),
    "ln": _checked("ln", math.log, lambda x: x > 0, "a positive argument of LN"),
    "round": _round,
    "sqrt": _checked("sqrt", math.sqrt, lambda x: x >= 0, "a non-negative argument of SQRT"),
}


def _divide(a, b):
    if b == 0.0:
        raise EvalProblem(f"division by zero ({a:.6g} / 0)", "a non-zero divisor")
    return a / b


def _mod(a, b):
    if b == 0.0:
        raise EvalProblem(f"MOD by zero ({a:.6g} MOD 0)", "a non-zero divisor")
    r = math.fmod(a, b)
    return r + abs(b) if r < 0.0 else r


def _power(a, b):
    if a < 0.0 and math.floor(b) != b:
        raise EvalProblem(f"negative number to a non-integer power ({a:.6g} ** {b:.6g})",
                          "an integer exponent for a negative base")
    try:
        return math.pow(a, b)
    except (OverflowError, ValueError):
        raise EvalProblem(f"{a:.6g} ** {b:.6g} is out of range", "a result below 1e308") from None


_APPLY = {
    "**": _power, "*": lambda a, b: a * b, "/": _divide, "mod": _mod,
    "+": lambda a, b: a + b, "-": lambda a, b: a - b,
    "eq": lambda a, b: 1.0 if abs(a - b) < TOLERANCE_EQUAL else 0.0,
    "ne": lambda a, b: 1.0 if abs(a - b) >= TOLERANCE_EQUAL else 0.0,
    "gt": lambda a, b: 1.0 if a > b else 0.0, "ge": lambda a, b: 1.0 if a >= b else 0.0,
    "lt": lambda a, b: 1.0 if a < b else 0.0, "le": lambda a, b: 1.0 if a <= b else 0.0,
    "and": lambda a, b: 0.0 if a == 0.0 or b == 0.0 else 1.0,
    "or": lambda a, b: 0.0 if a == 0.0 and b == 0.0 else 1.0,
    "xor": lambda a, b: 1.0 if (a == 0.0) != (b == 0.0) else 0.0,
}


#: The largest numbered parameter (LinuxCNC's RS274NGC_MAX_PARAMETERS - 1).
MAX_NUMBERED = 5601


def parameter_number(n):
    """The parameter number ``n`` (a float read from the program) as an int; EvalProblem if it is not one."""
    k = int(round(n))
    if abs(n - k) > 1e-4 or not 1 <= k <= MAX_NUMBERED:
        raise EvalProblem(f"parameter number {n:g} out of range",
                          f"a whole parameter number from 1 to {MAX_NUMBERED}")
    return k


def finite(value):
    """``value`` if it is a finite number; EvalProblem if arithmetic made it infinite or NaN."""
    if value - value == 0.0:
        return value
    raise EvalProblem(f"value {value} out of range", "a value below 1e308 in size")


class Const:
    """A value known when it is read (a plain number): evaluated without a call."""

    __slots__ = ("value",)

    def __init__(self, value):
        self.value = value

    def __call__(self, params):
        return self.value


def _const(f):
    return isinstance(f, Const)


def read_number(s, i):
    """Read ``[+-]digits[.digits]`` at ``s[i]``; return ``(value, next index)``."""
    j = i
    if j < len(s) and s[j] in "+-":
        j += 1
    k = j
    while k < len(s) and s[k] in _DIGITS:
        k += 1
    text = s[j:k]
    if not text or text.count(".") > 1 or text == ".":
        raise SyntaxProblem(i, "malformed number" if text or j > i else "missing number",
                            "a number such as 1, -2.5 or .5", end=k)
    value = float(text)
    if value == math.inf:
        raise SyntaxProblem(i, "number out of range", "a number below 1e308 in size", end=k)
    return (-value if s[i] == "-" else value), k


def read_value(s, i):
    """Read a real value at ``s[i]``: a number, ``#`` parameter, ``[expression]`` or function; with a sign.

    Returns ``(function of the parameter store, next index)``.
    """
    if i >= len(s):
        raise SyntaxProblem(i, "missing number", "a number, #parameter or [expression]")
    c = s[i]
    if c in "+-" and i + 1 < len(s) and (s[i + 1] in "[#" or (
            s[i + 1].isalpha() and any(s.startswith(f + "[", i + 1) for f in FUNCTIONS))):
        f, j = read_value(s, i + 1)
        if c == "+":
            return f, j
        if _const(f):
            return Const(-f.value), j
        return (lambda p: -f(p)), j
    if c == "[":
        return read_expression(s, i)
    if c == "#":
        ref, j = read_parameter(s, i)
        return ref.reader(), j
    if c.isalpha():
        return _read_function(s, i)
    value, j = read_number(s, i)
    return Const(value), j


def read_expression(s, i):
    """Read ``[ ... ]`` at ``s[i]`` (which is ``[``)."""
    start = i
    operands, ops = [], []
    f, i = read_value(s, i + 1)
    operands.append(f)
    while True:
        if i >= len(s):
            raise SyntaxProblem(start, "expression never closed", "a ] to close the [", end=len(s))
        if s[i] == "]":
            i += 1
            break
        for op in _OPERATORS:
            if s.startswith(op, i):
                break
        else:
            raise SyntaxProblem(i, f"'{s[i]}' is not an operator",
                                "a binary operator (** * / MOD + - EQ NE GT GE LT LE AND OR XOR) or ]")
        f, i = read_value(s, i + len(op))
        # Reduce while the operator on the stack binds at least as tightly (left association).
        while ops and _BINARY[ops[-1]] >= _BINARY[op]:
            _reduce(operands, ops)
        ops.append(op)
        operands.append(f)
    while ops:
        _reduce(operands, ops)
    return operands[0], i


def _reduce(operands, ops):
    op = ops.pop()
    b = operands.pop()
    a = operands.pop()
    g = _APPLY[op]
    if _const(a) and _const(b):
        try:
            operands.append(Const(g(a.value, b.value)))
            return
        except EvalProblem:
            pass                     # raised when the block runs, with its line and column
    operands.append(lambda p: g(a(p), b(p)))


def _read_function(s, i):
    for name in _FUNCTIONS_LONGEST:
        if s.startswith(name, i) and s.startswith("[", i + len(name)):
            break
    else:
        j = i
        while j < len(s) and s[j].isalpha():
            j += 1
        raise SyntaxProblem(i, f"unknown function or missing number '{s[i:j].upper()}'",
                            "a number, #parameter, [expression] or one of the functions "
                            + " ".join(n.upper() for n in FUNCTIONS))
    j = i + len(name)
    if name == "exists":
        if not s.startswith("[#<", j):
            raise SyntaxProblem(j, "EXISTS without a named parameter", "EXISTS[#<name>]")
        ref, k = read_parameter(s, j + 1)
        if k >= len(s) or s[k] != "]":
            raise SyntaxProblem(k, "EXISTS not closed", "EXISTS[#<name>]")
        return (lambda p: 1.0 if p.exists(ref.name) else 0.0), k + 1
    arg, j = read_expression(s, j)
    if name == "atan":
        if not s.startswith("/[", j):
            raise SyntaxProblem(j, "ATAN without its second argument", "ATAN[y]/[x]")
        arg2, j = read_expression(s, j + 1)
        return (lambda p: math.degrees(math.atan2(arg(p), arg2(p)))), j
    g = _UNARY[name]
    if _const(arg):
        try:
            return Const(g(arg.value)), j
        except EvalProblem:
            pass
    return (lambda p: g(arg(p))), j


class ParameterRef:
    """A ``#`` reference: numbered (``index`` a function of the store) or named (``name``)."""

    __slots__ = ("index", "name")

    def __init__(self, index=None, name=None):
        self.index, self.name = index, name

    def reader(self):
        """A function of the store giving the parameter's value."""
        if self.name is not None:
            name = self.name
            return lambda p: p.get_named(name)
        index = self.index
        if _const(index):
            n = index.value
            try:
                k = parameter_number(n)
            except EvalProblem:
                return lambda p: p.get(n)        # refused when the block runs, with its line and column
            return lambda p: p.get_number(k)
        return lambda p: p.get(index(p))

    def describe(self, params=None):
        """``#<name>`` or ``#n`` (the number evaluated when ``params`` is given)."""
        if self.name is not None:
            return f"#<{self.name}>"
        if _const(self.index):
            return f"#{self.index.value:g}"
        return f"#{self.index(params):g}" if params is not None else "#[...]"


def read_parameter(s, i):
    """Read ``#n``, ``#[expr]``, ``##n`` or ``#<name>`` at ``s[i]`` (which is ``#``)."""
    j = i + 1
    if j < len(s) and s[j] == "<":
        k = s.find(">", j + 1)
        if k < 0:
            raise SyntaxProblem(i, "named parameter never closed", "#<name> with a closing >")
        name = s[j + 1:k]
        if not name:
            raise SyntaxProblem(i, "empty parameter name", "#<name>")
        return ParameterRef(name=name), k + 1
    if j >= len(s):
        raise SyntaxProblem(i, "# without a parameter", "#1 to #5601, #<name> or #[expression]")
    index, k = read_value(s, j)
    return ParameterRef(index=index), k
