"""O-word control flow: subroutines, if/elseif/else, while, do/while, repeat, break and continue.

The program's O-word lines are matched once, before it runs (sub with endsub, if with its branches and
endif, loops with their ends), so a jump is a table look-up and a loop costs nothing to re-enter. A
subroutine may be defined anywhere in the file; the main program skips over its body. A call saves the
caller's ``#1``-``#30``, passes the arguments in them, and gives the subroutine its own named locals;
``return [value]`` or ``endsub [value]`` sets ``#<_value>`` (and ``#<_value_returned>`` to 1). A
subroutine in a separate file (LinuxCNC looks for ``name.ngc`` on its SUBROUTINE_PATH) is refused.
"""

import re

from axislab.contour.ngc.expressions import EvalProblem, finite
from axislab.contour.ngc.state import Frame, MAX_CALL_DEPTH, Refusal

_OLINE = re.compile(r"^\s*/?\s*(?:[nN][\s\d]*)?[oO]")
_LOOPS = ("while", "do", "repeat")
_ONE_ARGUMENT = frozenset(("if", "elseif", "while", "repeat"))


class Control:
    """The O-word structure of one program and its execution."""

    def __init__(self, it, start, end):
        self.it = it
        self.subs = {}
        self.partner = {}
        self.bad = {}
        self.main_repeats = {}
        self.texts = {}                       # line index -> the O-word as messages name it
        stack = []
        lines = it.lines
        #: Whether the program has O-word lines: without them no line runs twice.
        self.has_owords = False
        for ip in range(start, end):
            line = lines[ip]
            if not ("o" in line or "O" in line) or not _OLINE.match(line):
                continue
            self.has_owords = True
            try:
                b = it.block_at(ip)
            except it.GcodeError:
                continue                      # raised if the program ever reaches it
            if b.oword is None:
                continue
            name, kw, _, _ = b.oword
            self._match(stack, ip, name, kw)
        for name, kw, ip, _ in stack:
            self.bad.setdefault(ip, (f"o{_label(name)} {kw} never closed", _closing(kw, name)))

    def _match(self, stack, ip, name, kw):
        top = stack[-1] if stack else None
        if kw in ("sub", "if", "while", "do", "repeat"):
            if kw == "while" and top and top[1] == "do" and top[0] == name:
                stack.pop()
                self.partner[top[2]] = ip
                self.partner[ip] = ("do-while", top[2])
                return
            if kw == "sub":
                outer = next((e for e in reversed(stack) if e[1] == "sub"), None)
                if outer is not None:
                    # LinuxCNC refuses a definition inside another once it passes the outer one.
                    self.bad.setdefault(outer[2], (f"o{_label(name)} sub on line {ip + 1} inside o{_label(outer[0])} "
                                                   "sub (a nested definition)",
                                                   "each o<name> sub ... endsub at the top level of the program"))
                elif name in self.subs or any(e[0] == name and e[1] == "sub" for e in stack):
                    first = self.subs[name][0] + 1 if name in self.subs else None
                    self.bad.setdefault(ip, (f"o{_label(name)} sub defined again"
                                             + (f" (first on line {first})" if first else ""),
                                             "one definition of each subroutine"))
            stack.append((name, kw, ip, []))
            return
        opener = {"endsub": "sub", "elseif": "if", "else": "if", "endif": "if", "endwhile": "while",
                  "endrepeat": "repeat"}.get(kw)
        if opener is not None:
            if not top or top[1] != opener or top[0] != name:
                self.bad[ip] = (f"o{_label(name)} {kw} without a matching o{_label(name)} {opener}",
                                f"o{_label(name)} {opener} before it (O-words close in the order they open)")
                return
            if kw in ("elseif", "else"):
                top[3].append(ip)
                return
            stack.pop()
            self.partner[top[2]] = (ip, top[3]) if opener == "if" else ip
            if opener == "sub":
                self.subs.setdefault(name, (top[2], ip))
            for branch in top[3]:
                self.partner[branch] = ip
            self.partner[ip] = top[2]
            return
        if kw in ("break", "continue"):
            for entry in reversed(stack):
                if entry[0] == name and entry[1] in _LOOPS:
                    self.partner[ip] = entry[2]
                    return
                if entry[1] == "sub":
                    break
            self.bad[ip] = (f"o{_label(name)} {kw} outside an o{_label(name)} loop",
                            f"o{_label(name)} {kw} inside o{_label(name)} while, do or repeat")
        # call, return: resolved when executed

    # ------------------------------------------------------------------------------------ execution
    def _value(self, b, f):
        it = self.it
        it.block = b
        try:
            return finite(f(it.params))
        except EvalProblem as e:
            raise Refusal(b.oword[3], _oword_text(b), e.problem, e.expected) from None

    def _repeats(self):
        return self.it.frames[-1].repeats if self.it.frames else self.main_repeats

    def execute(self, b, ip):
        """Execute the O-word line ``b`` at index ``ip``; return the next index (None: the program ended)."""
        it = self.it
        name, kw, args, index = b.oword
        word = self.texts.get(ip)
        if word is None:
            word = self.texts[ip] = _oword_text(b)
        if ip in self.bad:
            problem, expected = self.bad[ip]
            raise Refusal(index, word, problem, expected)
        if kw in _ONE_ARGUMENT and len(args) != 1:
            raise Refusal(index, word, f"o{_label(name)} {kw} without a [condition]" if args == []
                           else f"o{_label(name)} {kw} with {len(args)} [expressions]",
                           f"one [expression] after o{_label(name)} {kw}")
        if kw not in _ONE_ARGUMENT and kw not in ("call", "return", "endsub") and args:
            raise Refusal(index, word, f"an [expression] after o{_label(name)} {kw}",
                           f"nothing after o{_label(name)} {kw}")
        p = self.partner
        if kw == "sub":
            return p[ip] + 1
        if kw == "call":
            return self._call(b, ip, name, args, index, word)
        if kw in ("return", "endsub"):
            return self._return(b, name, kw, args, index, word)
        if kw == "if":
            end, branches = p[ip]
            if self._value(b, args[0]) != 0.0:
                return ip + 1
            for branch in branches:
                bb = it.block_at(branch)
                if bb.oword[1] == "else":
                    return branch + 1
                if len(bb.oword[2]) != 1:
                    raise it.error(bb.oword[3], _oword_text(bb), "elseif without a [condition]",
                                   "one [expression] after elseif", block=bb)
                if self._value(bb, bb.oword[2][0]) != 0.0:
                    return branch + 1
            return end + 1
        if kw in ("elseif", "else"):
            return p[ip] + 1             # the branch before it was taken
        if kw in ("endif", "do"):
            return ip + 1
        if kw == "while":
            link = p.get(ip)
            if isinstance(link, tuple):                   # the end of do ... while
                return link[1] + 1 if self._value(b, args[0]) != 0.0 else ip + 1
            return ip + 1 if self._value(b, args[0]) != 0.0 else link + 1
        if kw == "endwhile":
            return p[ip]
        if kw == "repeat":
            count = self._value(b, args[0])
            if round(count) <= 0:
                return p[ip] + 1
            self._repeats()[ip] = int(round(count))
            return ip + 1
        if kw == "endrepeat":
            opener = p[ip]
            reps = self._repeats()
            reps[opener] = reps.get(opener, 1) - 1
            if reps[opener] > 0:
                return opener + 1
            reps.pop(opener, None)
            return ip + 1
        if kw in ("break", "continue"):
            opener = p[ip]
            okw = it.block_at(opener).oword[1]
            end = p[opener]
            if okw == "repeat":
                if kw == "break":
                    self._repeats().pop(opener, None)
                    return end + 1
                return end
            if okw == "do":
                return end + 1 if kw == "break" else end
            return end + 1 if kw == "break" else opener
        raise Refusal(index, word, f"unknown O-word keyword {kw}", "an O-word keyword")

    def _call(self, b, ip, name, args, index, word):
        it = self.it
        if name not in self.subs:
            raise Refusal(index, word, f"no subroutine o{_label(name)} in this program (LinuxCNC would look for "
                           f"a file {name}.ngc on its SUBROUTINE_PATH; axislab reads one file)",
                           f"o{_label(name)} sub ... o{_label(name)} endsub in the program")
        if len(args) > 30:
            raise Refusal(index, word, f"{len(args)} arguments", "at most 30 arguments (#1 to #30)")
        if len(it.frames) >= MAX_CALL_DEPTH:
            raise Refusal(index, word, f"subroutines nested {MAX_CALL_DEPTH} deep (endless recursion?)",
                           f"at most {MAX_CALL_DEPTH} nested calls")
        values = [self._value(b, f) for f in args]
        numbered = it.params.numbered
        saved = {k: numbered.get(k) for k in range(1, 31)}
        for k in range(1, 31):
            numbered[k] = values[k - 1] if k <= len(values) else 0.0
        it.frames.append(Frame(name, ip + 1, saved, b.line))
        it.params.frames.append({})
        it.params.set_state("_value_returned", 0.0)
        return self.subs[name][0] + 1

    def _return(self, b, name, kw, args, index, word):
        it = self.it
        if not it.frames:
            raise Refusal(index, word, f"o{_label(name)} {kw} outside a subroutine call",
                           f"o{_label(name)} {kw} only inside o{_label(name)} sub ... endsub, reached by a call")
        frame = it.frames[-1]     # LinuxCNC returns from the current call whatever the label (retval.ngc)
        if len(args) > 1:
            raise Refusal(index, word, f"{len(args)} return values", "at most one [value]")
        value = self._value(b, args[0]) if args else None
        it.frames.pop()
        it.params.frames.pop()
        numbered = it.params.numbered
        for k, v in frame.saved.items():
            if v is None:
                numbered.pop(k, None)
            else:
                numbered[k] = v
        if value is not None:
            it.params.set_state("_value", value)
            it.params.set_state("_value_returned", 1.0)
        return frame.return_ip


def _label(name):
    return name if name.isdigit() else f"<{name}>"


def _oword_text(b):
    name, kw = b.oword[0], b.oword[1]
    return f"O{_label(name)} {kw}"


def _closing(kw, name):
    return {"sub": "endsub", "if": "endif", "while": "endwhile", "do": "while [condition]",
            "repeat": "endrepeat"}.get(kw, "its end").join((f"o{_label(name)} ", ""))
