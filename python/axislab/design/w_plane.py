"""Where to look at z-plane roots: at a fast sample rate every root of a discretised plant or compensator
sits within a hair of z = 1 (eq 3.9's poles at T = 0.1 ms are all within 0.03 of it), and a view of the
unit circle draws them on one dot. Mapped to the w-plane by the inverse of the bilinear transform,
``w = (2/T)(z - 1)/(z + 1)`` (Oei 1996, eq 4.1), they spread out again: w ≈ s for |sT| ≪ 1 (exactly the
continuous root for Tustin without prewarp), the unit circle becomes the imaginary axis, and stability is
Re w < 0 as in the s-plane."""

from __future__ import annotations

import numpy as np

#: Roots within this distance of z = 1 (all of them) are drawn in the w-plane: a unit-circle view 2.4 wide
#: (the PNG's, equal scales) would put them within 8 % of its width of each other, and a page's wide plot
#: with equal scales, ±4.5 across, within 2 %. (At 0.05, eq 4.2's compensator at 10 ms, Tustin poles at 1
#: and 0.931, examples/bender-eq42.toml, stayed in the z-plane on one dot.)
CROWDED = 0.1


def to_w(z, period):
    """The w-plane image ``(2/T)(z - 1)/(z + 1)`` [rad/s] of z-plane roots (Oei 1996, eq 4.1, inverted).

    Parameters
    ----------
    z : array_like
        z-plane roots.
    period : float
        Sample period T [s], > 0.

    Returns
    -------
    numpy.ndarray of complex
        One image per root; a root at z = -1 (a Tustin or matched zero at Nyquist) maps to w = ∞, returned
        as ``inf``.

    Examples
    --------
    >>> import numpy as np
    >>> w = to_w([np.exp(-2.0 * 1e-3)], 1e-3)       # the ZOH image of s = -2 at T = 1 ms
    >>> round(float(w[0].real), 6), float(w[0].imag)
    (-2.0, 0.0)
    >>> to_w([-1.0], 1e-3)[0]
    np.complex128(inf+0j)
    """
    z = np.asarray(z, complex).ravel()
    if not (isinstance(period, (int, float)) and period > 0):
        raise ValueError(f"period: expected a sample period > 0 [s], not {period!r}")
    out = np.full(z.shape, complex(np.inf))
    finite = np.abs(z + 1.0) > 1e-12
    out[finite] = (2.0 / period) * (z[finite] - 1.0) / (z[finite] + 1.0)
    return out


def crowded_at_one(poles, within=CROWDED):
    """True when every pole lies within ``within`` of z = 1, so that a view of the unit circle cannot tell
    them apart and the w-plane (:func:`to_w`) should be drawn instead. Zeros are not asked: the sampling
    zeros of ZOH (near z = -1), the Tustin and matched zeros at z = -1 and the backward rule's at z = 0 lie
    far from 1 whatever the period; :func:`near_one` says which roots a w-plane view holds.

    Examples
    --------
    >>> import numpy as np
    >>> crowded_at_one(np.exp(np.array([-0.245, -3, -55 + 260j]) * 1e-4))   # eq 3.9 at 0.1 ms
    True
    >>> crowded_at_one([1.0, 0.9311])        # eq 4.2's compensator by Tustin at 10 ms: poles 0 and -7.13 rad/s
    True
    >>> crowded_at_one([0.5, 0.9])
    False
    """
    z = np.asarray(poles, complex).ravel()
    return bool(z.size) and bool(np.all(np.abs(z - 1.0) < within))


def near_one(z, within=CROWDED):
    """The mask of the roots within ``within`` of z = 1: those a w-plane view holds; the others (a sampling
    zero, a zero at z = -1 or 0) map a few 1/T away or to infinity and are named beside the view instead.

    Examples
    --------
    >>> near_one([0.9999, -0.998, 0.0]).tolist()
    [True, False, False]
    """
    return np.abs(np.asarray(z, complex).ravel() - 1.0) < within


def root_list(z):
    """Roots as a short text, reals without an imaginary part: ``"-0.9982, 0"``.

    Examples
    --------
    >>> root_list([-0.99823, 0.5 + 0.25j])
    '-0.9982, 0.5+0.25j'
    """
    return ", ".join(f"{complex(r).real:.4g}" if abs(complex(r).imag) < 1e-9 else f"{complex(r):.4g}"
                     for r in np.asarray(z, complex).ravel())
