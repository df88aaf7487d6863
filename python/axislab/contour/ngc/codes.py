"""The G and M codes of LinuxCNC's NGC dialect: their modal groups, and what axislab does with each.

Codes are keyed by ten times their number (``G59.1`` is 591) so that decimal codes compare exactly.
A code is either executed (``G_GROUP`` / ``M_GROUP``), accepted as moving no axis and counted
(``M_IGNORED``, ``G_IGNORED``), or refused: ``REFUSED`` names what LinuxCNC does with it, and a code
LinuxCNC does not know at all is refused as such (every message says which).
"""

#: G code (x10) -> modal group, for the codes axislab executes.
G_GROUP = {}
for _group, _codes in {
    "motion": (0, 10, 20, 30, 730, 800, 810, 820, 830, 850, 860, 870, 890),
    "non-modal": (40, 100, 280, 281, 300, 301, 530, 920, 921, 922, 923),
    "plane": (170, 180, 190, 171, 181, 191),
    "distance": (900, 910),
    "arc distance": (901, 911),
    "feed mode": (930, 940, 950),
    "units": (200, 210),
    "cutter compensation": (400, 410, 420, 411, 421),
    "tool length offset": (430, 431, 432, 490),
    "retract": (980, 990),
    "coordinate system": (540, 550, 560, 570, 580, 590, 591, 592, 593),
    "path control": (610, 611, 640),
    "spindle speed mode": (970,),
}.items():
    for _c in _codes:
        G_GROUP[_c] = _group

#: G codes LinuxCNC has and axislab refuses, with the reason.
REFUSED_G = {
    50: "cubic spline G5", 51: "quadratic B-spline G5.1", 52: "NURBS G5.2", 53: "NURBS G5.3",
    70: "lathe diameter mode G7", 80: "lathe radius mode G8",
    330: "spindle-synchronized motion G33", 331: "rigid tapping G33.1",
    382: "probing G38.2", 383: "probing G38.3", 384: "probing G38.4", 385: "probing G38.5",
    700: "lathe finishing cycle G70", 710: "lathe roughing cycle G71", 711: "lathe roughing cycle G71.1",
    712: "lathe roughing cycle G71.2", 720: "lathe roughing cycle G72", 721: "lathe roughing cycle G72.1",
    722: "lathe roughing cycle G72.2", 740: "left-hand tapping cycle G74 (spindle-synchronized)",
    760: "lathe threading cycle G76", 840: "right-hand tapping cycle G84 (spindle-synchronized)",
    880: "boring cycle G88 (stops for the operator to retract by hand)",
    960: "constant surface speed G96",
}

#: M codes executed: the program stops and ends.
M_STOPS = {0: "M0", 1: "M1", 60: "M60"}
M_ENDS = (2, 30)
#: M code -> modal group (LinuxCNC's), for the codes accepted as moving no axis.
M_IGNORED = {3: "spindle", 4: "spindle", 5: "spindle", 19: "spindle", 6: "tool change", 61: "tool change",
             7: "coolant", 8: "coolant", 9: "coolant", 48: "override", 49: "override", 50: "override",
             51: "override", 52: "override", 53: "override", 62: "i/o", 63: "i/o", 64: "i/o", 65: "i/o",
             66: "i/o", 67: "i/o", 68: "i/o"}
REFUSED_M = {70: "saving the modal state M70", 71: "invalidating the saved modal state M71",
             72: "restoring the modal state M72", 73: "saving the modal state for the subroutine M73"}

#: Letters LinuxCNC reads as words, and what axislab does with the ones it refuses.
REFUSED_LETTERS = {"a": "the A axis", "b": "the B axis", "c": "the C axis", "u": "the U axis",
                   "v": "the V axis", "w": "the W axis", "e": "the E word (G70 G76 M66-M68; G-code numbers have no exponent: 1e5 is 1 and the E word)"}
KNOWN_LETTERS = frozenset("dfghijklmnpqrstxyz$@^")


def g_name(code10):
    """``"G59.1"`` for 591."""
    return f"G{code10 // 10}" if code10 % 10 == 0 else f"G{code10 // 10}.{code10 % 10}"
