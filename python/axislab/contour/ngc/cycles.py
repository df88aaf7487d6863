"""Canned cycles G73 G81 G82 G83 G85 G86 G87 G89, expanded into moves as LinuxCNC's interp_cycles.cc does.

The cycle works in the selected plane: ``aa``/``bb`` are its in-plane axes and the levels are along its
normal axis (Z in G17). Before the first repeat, a tool below the R level rises to it; each repeat moves
to the hole at the clearance level (the R level in G99, the initial level in G98 if that is higher),
goes down to R, and runs the cycle, whose last move returns to the clearance level. In G91 the hole
positions are increments repeated L times, R is measured from the initial level and the bottom from R.
``R``, the bottom, ``P``, ``Q`` and G87's ``I J K`` are remembered while the same cycle continues. The
pecking cycles retract by LinuxCNC's G83_RAPID_DELTA, 0.010 in (0.254 mm).
"""

import math

from axislab.contour.ngc.state import PLANES

#: LinuxCNC's G83_RAPID_DELTA [in]: how far above the last depth a peck returns before feeding again.
PECK_CLEARANCE_INCH = 0.010
CYCLES = ("G73", "G81", "G82", "G83", "G85", "G86", "G87", "G89")
_LETTERS = "xyz"
_OFFSETS = "ijk"


class CycleMemory:
    """What a canned cycle remembers between blocks (LinuxCNC's ``cycle_*`` settings)."""

    def __init__(self):
        self.r = self.cc = self.p = self.q = None
        self.i = self.j = self.k = 0.0
        self.il, self.il_flag = 0.0, False


def run_cycle(it, code, w, index, word, refuse):
    """Expand canned cycle ``code`` for the block's words ``w`` (letter -> (value, index, text))."""
    if it.plane not in ("G17", "G18", "G19"):
        raise refuse(index, word, f"canned cycle in the {it.plane} plane", "G17, G18 or G19 (the UVW planes are not supported)")
    if it.feed_mode == "G93":
        raise refuse(index, word, "canned cycle in inverse time (G93)", "G94 or G95 for a canned cycle")
    a, b, n = PLANES[it.plane]
    mem = it.cycle
    same = it.motion == code
    if "r" in w:
        r_word = w["r"][0]
    elif same and mem.r is not None:
        r_word = mem.r
    else:
        raise refuse(index, word, f"{code} without an R level", f"an R word (the retract level) with the first {code}")
    if "l" in w:
        lv = w["l"][0]
        if lv != int(lv) or lv < 1:
            raise refuse(w["l"][1], w["l"][2], "not a whole number of repeats >= 1", "L1, L2, ... (repeats)")
        repeats = int(lv)
    else:
        repeats = 1
    nl = _LETTERS[n]
    if nl in w:
        cc_word = w[nl][0]
    elif same and mem.cc is not None:
        cc_word = mem.cc
    else:
        raise refuse(index, word, f"{code} without a {nl.upper()} word (the bottom of the hole)",
                     f"a {nl.upper()} word with the first {code}")
    p_word = q_word = None
    if code in ("G82", "G86", "G89"):
        p_word = w["p"][0] if "p" in w else (mem.p if same else None)
        if p_word is None:
            raise refuse(index, word, f"{code} without a P word (the dwell)", f"a P word [s] with the first {code}")
        if p_word < 0:
            raise refuse(w["p"][1], w["p"][2], "negative dwell", "P >= 0 [s]")
    if code in ("G73", "G83"):
        q_word = w["q"][0] if "q" in w else (mem.q if same else None)
        if q_word is None:
            raise refuse(index, word, f"{code} without a Q word (the peck depth)", f"a Q word > 0 with the first {code}")
        if q_word <= 0:
            raise refuse(w["q"][1] if "q" in w else index, w["q"][2] if "q" in w else word,
                         f"peck depth Q{q_word:g}", "a Q word > 0")
    if code in ("G86", "G87") and it.spindle is None:
        raise refuse(index, word, f"{code} with the spindle stopped", f"M3 or M4 before {code}")
    offsets = None
    if code == "G87":
        for letter in "ijk":
            if letter in w:
                setattr(mem, letter, w[letter][0])
            elif not same:
                raise refuse(index, word, f"G87 without {letter.upper()}", "I, J and K with the first G87")
        offsets = {"i": mem.i, "j": mem.j, "k": mem.k}
    cur = it.program_position()
    if mem.il_flag:
        old_cc = mem.il
    else:
        old_cc = mem.il = cur[n]
        mem.il_flag = True
    al, bl = _LETTERS[a], _LETTERS[b]
    polar = "@" in w or "^" in w            # G17 only (the block refuses it in other planes)
    inc_r = inc_t = 0.0
    if it.absolute:
        inc_a = inc_b = 0.0
        r, cc = r_word, cc_word
        if polar:
            # LinuxCNC's convert_cycle_xy: a missing polar word keeps the current point's radius or angle.
            radius = w["@"][0] if "@" in w else math.hypot(cur[b], cur[a])
            theta = math.radians(w["^"][0]) if "^" in w else math.atan2(cur[b], cur[a])
            aa, bb = radius * math.cos(theta), radius * math.sin(theta)
        else:
            aa = w[al][0] if al in w else cur[a]
            bb = w[bl][0] if bl in w else cur[b]
    else:
        inc_a = w[al][0] if al in w else 0.0
        inc_b = w[bl][0] if bl in w else 0.0
        inc_r = w["@"][0] if "@" in w else 0.0
        inc_t = math.radians(w["^"][0]) if "^" in w else 0.0
        r = r_word + old_cc
        cc = r + cc_word
        aa, bb = cur[a], cur[b]
    if r < cc:
        raise refuse(index, word, f"R level {r:g} below the bottom {cc:g}", f"R above the {nl.upper()} of the hole")

    def point(pa, pb, level):
        p = [0.0, 0.0, 0.0]
        p[a], p[b], p[n] = pa, pb, level
        return it.to_machine(p)

    def traverse(pa, pb, level):
        it.emit_line(point(pa, pb, level), True, index, word)

    def feed(pa, pb, level):
        it.emit_line(point(pa, pb, level), False, index, word)

    # At most 5 moves a hole, and a peck cycle's moves per peck: refused before any is made.
    per_hole = 5 + (3 * math.ceil(max(r - cc, 0.0) / q_word) if code in ("G73", "G83") else 0)
    it.room(repeats * per_hole, w["l"][1] if "l" in w else index, w["l"][2] if "l" in w else word)
    current_cc = cur[n]
    if old_cc < r:
        traverse(cur[a], cur[b], r)
        old_cc = current_cc = r
    clear = r if it.retract_r else old_cc
    rapid_delta = PECK_CLEARANCE_INCH * (1.0 if it.inch else 25.4)
    for repeat in range(repeats, 0, -1):
        aa += inc_a
        bb += inc_b
        # Each repeat adds the polar increments about the program's XY zero (LinuxCNC's CYCLE_MACRO).
        for inc, letter in ((inc_r, "@"), (inc_t, "^")):
            if not inc:
                continue
            if aa == 0 and bb == 0:
                raise refuse(w[letter][1], w[letter][2], "incremental polar move from the origin (no angle to "
                             "add to)", "an incremental polar move away from the program's XY zero, or G90")
            t, rr = math.atan2(bb, aa), math.hypot(bb, aa)
            if letter == "@":
                rr += inc
            else:
                t += inc
            aa, bb = rr * math.cos(t), rr * math.sin(t)
        if repeat == repeats and current_cc > r:
            traverse(aa, bb, current_cc)
            traverse(aa, bb, r)
        else:
            traverse(aa, bb, clear)
            if clear > r:
                traverse(aa, bb, r)
        if code == "G81":
            feed(aa, bb, cc)
            traverse(aa, bb, clear)
        elif code in ("G82", "G86"):
            # G86 also stops the spindle at the bottom and restarts it: no axis moves for that.
            feed(aa, bb, cc)
            it.emit_dwell(p_word, "G4", index)
            traverse(aa, bb, clear)
        elif code in ("G73", "G83"):
            depth = r - q_word
            while depth > cc:
                feed(aa, bb, depth)
                if code == "G83":
                    traverse(aa, bb, r)
                traverse(aa, bb, depth + rapid_delta)
                depth -= q_word
            feed(aa, bb, cc)
            traverse(aa, bb, clear)
        elif code == "G85":
            feed(aa, bb, cc)
            feed(aa, bb, r)
            traverse(aa, bb, clear)
        elif code == "G89":
            feed(aa, bb, cc)
            it.emit_dwell(p_word, "G4", index)
            feed(aa, bb, clear)
        elif code == "G87":
            oa, ob = aa + offsets[_OFFSETS[a]], bb + offsets[_OFFSETS[b]]
            middle = offsets[_OFFSETS[n]] + (0.0 if it.absolute else cc)
            traverse(oa, ob, r)
            traverse(oa, ob, cc)
            traverse(aa, bb, cc)
            feed(aa, bb, middle)
            feed(aa, bb, cc)
            traverse(oa, ob, cc)
            traverse(oa, ob, clear)
            traverse(aa, bb, clear)
    mem.r, mem.cc = r_word, cc_word
    if p_word is not None:
        mem.p = p_word
    if q_word is not None:
        mem.q = q_word
