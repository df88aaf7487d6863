"""Executing one block (a line that is not an O-word command) in LinuxCNC's order of execution."""

import math

from axislab.contour.ngc import codes
from axislab.contour.ngc.cycles import CYCLES, run_cycle
from axislab.contour.ngc.moves import new_move
from axislab.contour.ngc.state import (AXES, PLANES, RADIUS_TOLERANCE, SAME, SPIRAL_ABS_TOLERANCE,
                                       SPIRAL_RELATIVE_TOLERANCE, Refusal)
_AXIS_USERS = (100, 280, 300, 920, 431)      # G10 G28 G30 G92 G43.1 take the axis words themselves
_G_EXPECTED = "a G code of LinuxCNC's dialect that axislab reads (docs/gcode.md lists them)"
_M_EXPECTED = "an M code of LinuxCNC's dialect that axislab reads (docs/gcode.md lists them)"
#: Plane -> the letters of its centre offsets (first, second in-plane axis) and how a message names them.
_ARC_OFFSETS = {"G17": ("ij", "I J"), "G18": ("ki", "I K"), "G19": ("jk", "J K")}
_AXIS_INDEX = tuple(enumerate(AXES))
_COORD = {540: 1, 550: 2, 560: 3, 570: 4, 580: 5, 590: 6, 591: 7, 592: 8, 593: 9}


def _whole(value, index, text, what, low=0):
    if value != int(value) or value < low:
        raise Refusal(index, text, "not a whole number" + (f" >= {low}" if low else ""), what)
    return int(value)


def execute_block(it, b):
    """Execute block ``b`` on interpreter ``it``; return True if it ends the program (M2, M30)."""
    ev = it.evaluate
    gs, ms, w = [], [], {}
    for letter, f, index, text in b.words:
        value = ev(f, index, text)
        if letter == "g":
            gs.append((int(round(value * 10)), value, index, text))
        elif letter == "m":
            ms.append((value, index, text))
        else:
            if letter in w:
                raise Refusal(index, text, f"second {letter.upper()} word on the line",
                               f"one {letter.upper()} word per line")
            w[letter] = (value, index, text)
    if b.assigns:
        values = [(ref, ref.index(it.params) if ref.name is None else None, ev(f, index, "#"), index)
                  for ref, f, index in b.assigns]
        for ref, number, value, index in values:
            try:
                if ref.name is None:
                    it.params.set(number, value)
                else:
                    it.params.set_named(ref.name, value)
            except Exception as e:   # EvalProblem: read-only or out of range
                raise Refusal(index, ref.describe(it.params), e.problem, e.expected) from None
    for kind, text in b.comments:
        if kind != "MSG":
            text = _substitute(it, text)
        it.messages.append((b.line, kind, text))
    if not gs and not ms and not w:
        return False
    groups = _g_groups(gs)
    mgroups = _m_groups(ms)
    for letter, (value, index, text) in w.items():
        if letter in codes.REFUSED_LETTERS:
            raise Refusal(index, text, f"{codes.REFUSED_LETTERS[letter]}: not supported by axislab (LinuxCNC "
                           "supports it)", "the axes X Y Z only (no rotary or UVW axes, no polar coordinates)")
        if letter not in codes.KNOWN_LETTERS:
            raise Refusal(index, text, "unknown word (LinuxCNC does not know it either)",
                           "a word of LinuxCNC's dialect: A-D F-N P-Z (docs/gcode.md)")
    axes = [x for x in AXES if x in w]
    polar = [w[x] for x in "@^" if x in w]
    if polar:
        # @ (radius) and ^ (angle) give X and Y (LinuxCNC's find_ends); not with X or Y themselves.
        if "x" in w or "y" in w:
            raise Refusal(polar[0][1], polar[0][2], "polar coordinates with an X or Y word",
                          "either @ ^ or X Y on a line")
        if it.plane != "G17":
            raise Refusal(polar[0][1], polar[0][2], f"polar coordinates in {it.plane} (LinuxCNC refuses them too)",
                          "@ ^ in the G17 plane only")
        axes = axes + [x for x in "@^" if x in w]     # they move X and Y: the line has axis words
    modal0 = groups.get("non-modal")
    motion_word = groups.get("motion")
    axis_user = None
    for key in ("non-modal", "tool length offset"):
        g = groups.get(key)
        if g and g[0] in _AXIS_USERS:
            axis_user = g
    if polar and (axis_user or (modal0 and modal0[0] == 530)):
        raise Refusal(polar[0][1], polar[0][2], f"polar coordinates with {(axis_user or modal0)[3]}",
                      "@ ^ only to give the end point of a motion, without G53 G10 G28 G30 G92 G43.1")
    if axis_user and motion_word and motion_word[0] != 800 and axes:
        raise Refusal(motion_word[2], motion_word[3], f"{motion_word[3]} and {axis_user[3]} both use the axis words",
                       "one G code that uses axis values per line")
    if motion_word:
        motion_to_be = codes.g_name(motion_word[0])
    elif axes and not axis_user:
        motion_to_be = it.motion
        if motion_to_be is None:
            _, index, text = min((w[x] for x in axes), key=lambda t: t[1])
            raise Refusal(index, text, "coordinates without a motion mode",
                           "G0, G1, G2 or G3 on this line or before")
    else:
        motion_to_be = None
    if motion_to_be == "G80" and axes and not axis_user:
        _, index, text = w[axes[0]]
        raise Refusal(index, text, "axis word with G80 (canned cycle off)", "G0 G1 G2 G3 or a cycle to move")
    _check_other_words(w, groups, mgroups, motion_to_be)
    # ---- execution, in LinuxCNC's order
    fm = groups.get("feed mode")
    if fm:
        new = codes.g_name(fm[0])
        if new != it.feed_mode and "G93" in (new, it.feed_mode):
            it.feed = it.feed_number = 0.0
        it.feed_mode = new
    if it.feed_mode == "G93" and "f" not in w:
        it.feed = 0.0
    if "f" in w:
        value, index, text = w["f"]
        if value < 0:
            raise Refusal(index, text, "negative feed", "a feed F >= 0 [units/min]")
        it.feed_number = value
        it.feed = value if it.feed_mode == "G93" else value * it.unit
    if "s" in w:
        value, index, text = w["s"]
        if value < 0:
            raise Refusal(index, text, "negative spindle speed", "S >= 0 [rpm]")
        it.speed = value
        it.ignored["S"] += 1
    if "t" in w:
        value, index, text = w["t"]
        it.selected = _whole(value, index, text, "a tool number T0, T1, ...")
        it.ignored["T"] += 1
    if "$" in w:
        it.ignored["$"] += 1
    for group in ("i/o", "tool change", "spindle", "coolant", "override"):
        for code, index, text in mgroups.get(group, ()):
            it.ignored[f"M{code}"] += 1
            if code == 6:
                it.tool = it.selected
            elif code == 61:
                it.tool = _whole(w["q"][0], w["q"][1], w["q"][2], "M61 Q<tool number>") if "q" in w else \
                    _refuse_missing(index, text, "M61 without Q", "M61 Q<tool number>")
            elif code in (3, 4):
                it.spindle = "cw" if code == 3 else "ccw"
            elif code == 5:
                it.spindle = None
            elif code in (7, 8):
                it.mist, it.flood = it.mist or code == 7, it.flood or code == 8
            elif code == 9:
                it.mist = it.flood = False
    if modal0 and modal0[0] == 40:
        if "p" not in w:
            raise Refusal(modal0[2], modal0[3], "G4 without a P word", "G4 P<seconds>")
        value, index, text = w["p"]
        if value < 0:
            raise Refusal(index, text, "negative dwell", "P >= 0 [s]")
        it.emit_dwell(value, "G4", modal0[2])
    g = groups.get("plane")
    if g:
        it.plane = codes.g_name(g[0])
    g = groups.get("units")
    if g:
        it.inch = g[0] == 200
    g = groups.get("cutter compensation")
    if g:
        it.ignored["G40"] += 1
    g = groups.get("tool length offset")
    if g:
        _tool_length(it, g, w)
    g = groups.get("coordinate system")
    if g:
        it.coord = _COORD[g[0]]
        base = 5201 + 20 * it.coord
        it.g5x = [it.params.numbered.get(base + i, 0.0) for i in range(3)]
    g = groups.get("path control")
    if g:
        p = w["p"][0] * it.unit if "p" in w and g[0] == 640 else None
        q = w["q"][0] * it.unit if "q" in w and g[0] == 640 else None
        for word, v in (("p", p), ("q", q)):
            if v is not None and v < 0:
                raise Refusal(w[word][1], w[word][2], "negative tolerance", "G64 P >= 0 and Q >= 0")
        it.path_mode, it.tolerance = codes.g_name(g[0]), p
        it.blending.append((b.line, it.path_mode, p, q))
    g = groups.get("distance")
    if g:
        it.absolute = g[0] == 900
    g = groups.get("arc distance")
    if g:
        it.ijk_absolute = g[0] == 901
    g = groups.get("retract")
    if g:
        it.retract_r = g[0] == 990
    g = groups.get("spindle speed mode")
    if g:
        it.ignored[g[3].upper()] += 1
    if modal0 and modal0[0] != 40 and modal0[0] != 530:
        _modal0(it, modal0, w, axes)
    if motion_to_be is not None:
        _motion(it, motion_to_be, motion_word, w, axes, modal0)
    for code, index, text in mgroups.get("stop", ()):
        if code in codes.M_ENDS:
            return True
        it.emit_dwell(0.0, codes.M_STOPS[code], index)
    return False


def _refuse_missing(index, text, problem, expected):
    raise Refusal(index, text, problem, expected)


def _substitute(it, text):
    """DEBUG/PRINT text with ``#n`` and ``#<name>`` replaced by their values (LinuxCNC prints %f)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            if text.startswith("<", i + 1):
                k = text.find(">", i + 2)
                if k > 0:
                    name = "".join(text[i + 2:k].split()).lower()
                    try:
                        out.append(f"{it.params.get_named(name):f}")
                    except Exception:
                        out.append("######")
                    i = k + 1
                    continue
            j = i + 1
            while j < n and text[j].isdigit():
                j += 1
            if j > i + 1:
                try:
                    out.append(f"{it.params.get(int(text[i + 1:j])):f}")
                except Exception:
                    out.append("######")
                i = j
                continue
        out.append(c)
        i += 1
    return "".join(out)


def _g_groups(gs):
    groups = {}
    for code, value, index, text in gs:
        if abs(value * 10 - code) > 1e-6 or code < 0:
            raise Refusal(index, text, "not a G code (LinuxCNC does not support it either)", _G_EXPECTED)
        if code in codes.REFUSED_G:
            raise Refusal(index, text, f"not supported by axislab (LinuxCNC supports it: {codes.REFUSED_G[code]})",
                           _G_EXPECTED)
        group = codes.G_GROUP.get(code)
        if group is None:
            raise Refusal(index, text, "not a G code (LinuxCNC does not support it either)", _G_EXPECTED)
        if group == "cutter compensation" and code != 400:
            raise Refusal(index, text, "cutter radius compensation: not supported by axislab (LinuxCNC supports "
                           "it)", "G40 (compensation off) and a tool path computed by the CAM system")
        if group in groups:
            if group == "motion" and 800 in (code, groups[group][0]) and code != groups[group][0]:
                # LinuxCNC lets G80 share a line with one other motion code, which wins (interp_read.cc).
                if code != 800:
                    groups[group] = (code, value, index, text)
                continue
            raise Refusal(index, text, f"second {group} code on the line (after {groups[group][3]})",
                           f"at most one {group} code per line")
        groups[group] = (code, value, index, text)
    return groups


def _m_groups(ms):
    groups, seen = {}, {}
    for value, index, text in ms:
        code = int(value) if value == int(value) else None
        if code in codes.M_STOPS or code in codes.M_ENDS:
            group = "stop"
        elif code in codes.M_IGNORED:
            group = codes.M_IGNORED[code]
        elif code in codes.REFUSED_M:
            raise Refusal(index, text, f"not supported by axislab (LinuxCNC supports it: {codes.REFUSED_M[code]})",
                           _M_EXPECTED)
        elif code is not None and 100 <= code <= 199:
            raise Refusal(index, text, "user-defined M code: not supported by axislab (LinuxCNC runs the program "
                           f"M{code} from its USER_M_PATH)", _M_EXPECTED)
        else:
            raise Refusal(index, text, "not an M code (LinuxCNC does not support it either)", _M_EXPECTED)
        prior = seen.get(group)
        if prior is not None and not (group == "coolant" and {prior, code} == {7, 8}):
            raise Refusal(index, text, f"second {group} M code on the line (after M{prior})",
                           f"at most one {group} M code per line")
        seen[group] = code
        groups.setdefault(group, []).append((code, index, text))
    if len(ms) > 4:
        value, index, text = ms[4]
        raise Refusal(index, text, "a fifth M code on the line", "at most four M codes per line")
    return groups


def _check_other_words(w, groups, mgroups, motion):
    """LinuxCNC's check_other_codes: a word no code on the line (or the modal motion) uses is an error."""
    modal0 = groups.get("non-modal", (None,))[0]
    tlo = groups.get("tool length offset", (None,))[0]
    path = groups.get("path control", (None,))[0]
    mcodes = {c for lst in mgroups.values() for c, _, _ in lst}
    cycle = motion in CYCLES
    arc = motion in ("G2", "G3")
    uses = {
        "d": (False, "G41 G42 (not supported)"),
        "h": (tlo in (430, 432), "G43 or G43.2"),
        "i": (arc or motion == "G87" or modal0 == 100, "G2 G3 G10 or G87"),
        "j": (arc or motion == "G87" or modal0 == 100, "G2 G3 G10 or G87"),
        "k": (arc or motion == "G87", "G2 G3 or G87"),
        "l": (cycle or modal0 == 100 or 66 in mcodes, "G10, a canned cycle or M66"),
        "p": (modal0 in (40, 100) or path == 640 or arc or motion in ("G82", "G86", "G89")
              or bool(mcodes & {50, 51, 52, 53, 62, 63, 64, 65, 66, 19}),
              "G2 G3 G4 G10 G64 G82 G86 G89 or M50-M53 M62-M66"),
        "q": (motion in ("G73", "G83") or modal0 == 100 or path == 640 or bool(mcodes & {61, 66, 67, 68, 19}),
              "G10 G64 G73 G83 M61 or M66-M68"),
        "r": (arc or cycle or modal0 == 100 or 19 in mcodes, "G2 G3 G10 or a canned cycle"),
    }
    for letter, (used, by) in uses.items():
        if letter in w and not used:
            value, index, text = w[letter]
            raise Refusal(index, text, f"{letter.upper()} word with no {by} to use it",
                           f"{letter.upper()} only with {by}")


def _tool_length(it, g, w):
    code, _, index, text = g
    if code == 490:
        it.tool_offset = [0.0, 0.0, 0.0]
    elif code == 431:
        it.tool_offset = [w[x][0] * it.unit if x in w else 0.0 for x in AXES]
    else:
        if code == 432 and "h" in w and any(x in w for x in AXES):
            raise Refusal(index, text, "G43.2 with both H and axis words", "G43.2 H<tool> on a line without X Y Z")
        if "h" in w:
            h = _whole(w["h"][0], w["h"][1], w["h"][2], "a tool number H0, H1, ...")
        elif code == 430:
            h = it.tool
        else:
            raise Refusal(index, text, "G43.2 without an H word", "G43.2 H<tool number>")
        entry = it.tools.get(h)
        if entry is None:
            if h == 0 or not it.tool_table_given:
                # Without a tool table every tool has zero offsets, as in rs274 run without one.
                if h and not it.tool_table_given:
                    note = ("no tool table: tool offsets taken as 0 (a G43/G43.2 H or an M6 with no tool table: give a "
                            "scenario's tool_table or tools, or parse(..., tools=...))")
                    if note not in it.notes:
                        it.notes.append(note)
                entry = {}
            else:
                where = w["h"] if "h" in w else (None, index, text)
                known = " ".join(f"T{t}" for t in sorted(it.tools)) or "none: pass tools= or a tool table"
                raise Refusal(where[1], where[2], f"tool {h} is not in the tool table",
                               f"a tool of the tool table ({known})")
        offs = [float(entry.get(x, 0.0)) for x in AXES]
        if code == 430:
            it.tool_offset = offs
        else:
            it.tool_offset = [a + o for a, o in zip(it.tool_offset, offs)]


def _modal0(it, g, w, axes):
    code, _, index, text = g
    u = it.unit
    P = it.params.numbered
    if code in (280, 300):
        base = 5161 if code == 280 else 5181
        if axes:
            target = _targets(it, w, axes, False)
            it.emit_line(target, True, index, text)
        stored = [P.get(base + i, 0.0) for i in range(3)]
        end = list(it.pos)
        for i, x in enumerate(AXES):
            if not axes or x in w:
                end[i] = stored[i]
        it.emit_line(end, True, index, text)
    elif code in (281, 301):
        base = 5161 if code == 281 else 5181
        for i in range(3):
            P[base + i] = it.pos[i]
    elif code == 920:
        if not axes:
            raise Refusal(index, text, "G92 without an axis word", "G92 X... Y... Z... (the coordinates to assign)")
        for i, x in enumerate(AXES):
            if x in w:
                it.g92[i] = it.pos[i] - it.g5x[i] - it.tool_offset[i] - w[x][0] * u
        for i in range(3):
            P[5211 + i] = it.g92[i]
        P[5210] = 1.0
    elif code in (921, 922):
        it.g92 = [0.0, 0.0, 0.0]
        if code == 921:
            for k in range(5211, 5220):
                P[k] = 0.0
        P[5210] = 0.0
    elif code == 923:
        it.g92 = [P.get(5211 + i, 0.0) for i in range(3)]
        P[5210] = 1.0
    elif code == 100:
        _g10(it, g, w, axes)


def _g10(it, g, w, axes):
    code, _, index, text = g
    u = it.unit
    P = it.params.numbered
    if "l" not in w:
        raise Refusal(index, text, "G10 without an L word", "G10 L1, L2, L10, L11 or L20")
    lv, li, lt = w["l"]
    if lv not in (1, 2, 10, 11, 20):
        raise Refusal(li, lt, "G10 L word not supported", "G10 L1, L2, L10, L11 or L20")
    if "p" not in w:
        raise Refusal(index, text, f"G10 L{lv:g} without a P word", f"G10 L{lv:g} P<number>")
    pv, pi, pt = w["p"]
    lv = int(lv)
    if lv in (2, 20):
        n = _whole(pv, pi, pt, "P0 (the current system) to P9 (G59.3)")
        if n > 9:
            raise Refusal(pi, pt, "coordinate system number out of range", "P0 (the current system) to P9 (G59.3)")
        n = n or it.coord
        if "r" in w and w["r"][0] != 0:
            raise Refusal(w["r"][1], w["r"][2], "rotated coordinate system: not supported by axislab (LinuxCNC "
                           "supports it)", "R0 or no R word")
        base = 5201 + 20 * n
        cur = it.program_position()
        for i, x in enumerate(AXES):
            if x in w:
                old = P.get(base + i, 0.0)
                P[base + i] = (cur[i] * u + old - w[x][0] * u) if lv == 20 else w[x][0] * u
        if n == it.coord:
            it.g5x = [P.get(base + i, 0.0) for i in range(3)]
        return
    tool = _whole(pv, pi, pt, "a tool number P1, P2, ...")
    entry = it.tools.setdefault(tool, {})
    if lv == 1:
        for x in AXES:
            if x in w:
                entry[x] = w[x][0] * u
        if "r" in w:
            entry["diameter"] = 2 * w["r"][0] * u
        return
    g593 = [P.get(5381 + i, 0.0) for i in range(3)]
    for i, x in enumerate(AXES):
        if x in w:
            if lv == 10:
                entry[x] = it.pos[i] - it.g5x[i] - it.g92[i] - w[x][0] * u
            else:
                entry[x] = it.pos[i] - g593[i] - w[x][0] * u


def _targets(it, w, axes, g53):
    """Machine end point [mm] of the axis words."""
    u = it.unit
    if g53:
        end = list(it.pos)
        for i, x in enumerate(AXES):
            if x in w:
                end[i] = w[x][0] * u
        return end
    prog = it.program_position()
    for i, x in enumerate(AXES):
        if x in w:
            prog[i] = w[x][0] if it.absolute else prog[i] + w[x][0]
    if "@" in w or "^" in w:
        polar_xy(it, w, prog)
    return it.to_machine(prog)


def polar_xy(it, w, prog):
    """Set ``prog``'s X and Y [program units] from the polar words ``@`` (radius) and ``^`` (angle,
    degrees) about the program's XY zero, as LinuxCNC's find_ends does: in G90 a missing word keeps the
    current point's radius or angle; in G91 ``@`` is added to the radius and then ``^`` to the angle."""
    x, y = prog[0], prog[1]
    if it.absolute:
        if "@" in w and "^" in w:
            r, t = w["@"][0], math.radians(w["^"][0])
        elif "@" in w:
            if x == 0 and y == 0:
                raise Refusal(w["@"][1], w["@"][2], "polar radius at the origin without an angle",
                              "an angle ^ with @ at the origin")
            r, t = w["@"][0], math.atan2(y, x)
        else:
            r, t = math.hypot(y, x), math.radians(w["^"][0])
        prog[0], prog[1] = r * math.cos(t), r * math.sin(t)
        return
    for letter in "@^":
        if letter not in w:
            continue
        if x == 0 and y == 0:
            raise Refusal(w[letter][1], w[letter][2], "incremental polar move from the origin (no angle to add to)",
                          "an incremental polar move away from the program's XY zero, or G90")
        t, r = math.atan2(y, x), math.hypot(y, x)
        if letter == "@":
            r += w["@"][0]
        else:
            t += math.radians(w["^"][0])
        x, y = r * math.cos(t), r * math.sin(t)
    prog[0], prog[1] = x, y


def _motion(it, motion, motion_word, w, axes, modal0):
    if motion_word:
        index, word = motion_word[2], motion_word[3]
    elif axes:
        _, index, word = min((w[x] for x in axes), key=lambda t: t[1])
    else:
        index, word = 0, motion
    it.code = motion
    if motion not in CYCLES:
        it.cycle.il_flag = False
    g53 = modal0 is not None and modal0[0] == 530
    if g53:
        if motion not in ("G0", "G1"):
            raise Refusal(modal0[2], modal0[3], f"G53 with {motion}", "G0 or G1 with G53")
        if not it.absolute:
            raise Refusal(modal0[2], modal0[3], "G53 in incremental distance mode (G91)", "G90 with G53")
    if motion == "G80":
        it.motion = None
        return
    if motion in CYCLES:
        run_cycle(it, motion, w, index, word, Refusal)
        it.motion = motion
        return
    it.motion = motion
    if motion in ("G0", "G1"):
        if axes:
            it.emit_line(_targets(it, w, axes, g53), motion == "G0", index, word)
        return
    _arc(it, motion, w, axes, index, word)


def _arc(it, motion, w, axes, index, word):
    b_ = it.block
    m = arc_move(it, motion, w, axes, index, word, b_.line, b_.column(index), b_.number)
    it.room(1, index, word)
    it.moves.append(m)
    it.pos = m.end


def arc_move(it, motion, w, axes, index, word, line, column, number):
    """The GcodeMove of arc ``motion`` ("G2" or "G3") for words ``w`` from the current position.

    Changes nothing: raises Refusal (at ``index``, ``word``) if the arc cannot be programmed. The block's
    ``line``, ``column`` and ``number`` go into the move. The plain-line reader executes its arcs with it.
    """
    plane = it.plane
    if plane not in PLANES:
        raise Refusal(index, word, f"arc in the {plane} plane", "G17, G18 or G19 (the UVW planes are not supported)")
    a, b, n = PLANES[plane]
    allowed, shown = _ARC_OFFSETS[plane]
    for letter in "ijk":
        if letter in w and letter not in allowed:
            raise Refusal(w[letter][1], w[letter][2], f"not an offset in the {plane} plane",
                           f"the centre offsets {shown} in {plane}")
    offsets = [x for x in allowed if x in w]
    u = it.unit
    inch = it.inch
    start = it.pos
    g5x, g92, tool = it.g5x, it.g92, it.tool_offset
    # The end point as _targets computes it, from the start's program coordinates ps.
    # (Written out per axis: a list comprehension costs more than its three terms here.)
    ps = [(start[0] - g5x[0] - g92[0] - tool[0]) / u, (start[1] - g5x[1] - g92[1] - tool[1]) / u,
          (start[2] - g5x[2] - g92[2] - tool[2]) / u]
    prog = list(ps)
    for i, x in _AXIS_INDEX:
        if x in w:
            prog[i] = w[x][0] if it.absolute else prog[i] + w[x][0]
    if "@" in w or "^" in w:
        polar_xy(it, w, prog)
    end = [prog[0] * u + g5x[0] + g92[0] + tool[0], prog[1] * u + g5x[1] + g92[1] + tool[1],
           prog[2] * u + g5x[2] + g92[2] + tool[2]]
    pe = [(end[0] - g5x[0] - g92[0] - tool[0]) / u, (end[1] - g5x[1] - g92[1] - tool[1]) / u,
          (end[2] - g5x[2] - g92[2] - tool[2]) / u]
    turns = 1
    if "p" in w:
        pv, pi, pt = w["p"]
        if abs(pv - round(pv)) > 0.001 or round(pv) < 1:
            raise Refusal(pi, pt, "not a whole number of turns >= 1", f"P1, P2, ... (turns) with {motion}")
        turns = int(round(pv))
    ccw = motion == "G3"
    sa, sb, ea, eb = ps[a], ps[b], pe[a], pe[b]
    if "r" in w:
        rv, ri, rt = w["r"]
        if offsets:
            raise Refusal(ri, rt, "radius and centre offsets together", f"either R or {shown}, not both")
        if sa == ea and sb == eb:
            raise Refusal(ri, rt, "R-form full circle (end point = start point)",
                           f"centre offsets {shown} for a full circle")
        if rv == 0:
            raise Refusal(ri, rt, "zero radius", "a radius R != 0")
        # LinuxCNC's arc_data_r: the centre lies on the chord's perpendicular bisector.
        radius = abs(rv)
        ma, mb = (sa + ea) / 2, (sb + eb) / 2
        half = math.hypot(ma - ea, mb - eb)
        if half - radius > RADIUS_TOLERANCE[inch]:
            raise Refusal(ri, rt, f"radius smaller than half the chord ({half:.6g} {'in' if inch else 'mm'})",
                           f"|R| >= {half:.6g}")
        if half / radius > 1 - 1e-12:
            half = radius
        if (motion == "G2") == (rv > 0):
            theta = math.atan2(eb - sb, ea - sa) - math.pi / 2
        else:
            theta = math.atan2(eb - sb, ea - sa) + math.pi / 2
        offset = radius * math.cos(math.asin(half / radius))
        ca, cb = ma + offset * math.cos(theta), mb + offset * math.sin(theta)
    else:
        if not offsets:
            raise Refusal(index, word, "arc without a centre", f"centre offsets {shown} or a radius R")
        ia = w[allowed[0]][0] if allowed[0] in w else 0.0
        ib = w[allowed[1]][0] if allowed[1] in w else 0.0
        ca, cb = (ia, ib) if it.ijk_absolute else (sa + ia, sb + ib)
        r0, r1 = math.hypot(ca - sa, cb - sb), math.hypot(ca - ea, cb - eb)
        unit = "in" if inch else "mm"
        if r0 < RADIUS_TOLERANCE[inch] or r1 < RADIUS_TOLERANCE[inch]:
            raise Refusal(index, word, "zero radius (centre at the start or end point)",
                           "a centre away from the start and end points")
        abs_err = abs(r0 - r1)
        rel_err = abs_err / max(r0, r1)
        tol = SPIRAL_ABS_TOLERANCE[inch]
        if abs_err > tol * 100 or (rel_err > SPIRAL_RELATIVE_TOLERANCE and abs_err > tol):
            raise Refusal(index, word, f"radius {r0:.6g} {unit} at the start, {r1:.6g} {unit} at the end",
                           f"start and end radii within {tol:.4g} {unit} or 0.1 % of each other (LinuxCNC's "
                           "tolerance)")
    # Back to machine coordinates: the offsets are a translation, so the centre moves with the points.
    centre_prog = list(ps)
    centre_prog[a], centre_prog[b] = ca, cb
    centre = [centre_prog[0] * u + g5x[0] + g92[0] + tool[0], centre_prog[1] * u + g5x[1] + g92[1] + tool[1],
              centre_prog[2] * u + g5x[2] + g92[2] + tool[2]]
    centre[n] = start[n]
    ma_, mb_ = centre[a], centre[b]
    t0 = math.atan2(start[b] - mb_, start[a] - ma_)
    t1 = math.atan2(end[b] - mb_, end[a] - ma_)
    chord = math.hypot(end[a] - start[a], end[b] - start[b])
    if chord <= SAME:
        sweep = 2 * math.pi
    else:
        sweep = ((t1 - t0) if ccw else (t0 - t1)) % (2 * math.pi) or 2 * math.pi
    sweep += 2 * math.pi * (turns - 1)
    r0m = math.hypot(start[a] - ma_, start[b] - mb_)
    r1m = math.hypot(end[a] - ma_, end[b] - mb_)
    length = math.hypot(0.5 * (r0m + r1m) * sweep, end[n] - start[n])
    feed = it.feed_for(length, index, word)
    return new_move("arc", start, tuple(end), feed, False, line, column, number, tuple(centre), plane,
                    "ccw" if ccw else "cw", sweep if ccw else -sweep, 0.0, None, it.tolerance)
