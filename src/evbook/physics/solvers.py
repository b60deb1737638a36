"""Brent's root finder for small scalar problems, in plain Python floats.

:func:`brentq` is Brent's method for a bracketed root, the algorithm of
``scipy.optimize.brentq`` (scipy's ``brentq.c``): inverse quadratic
interpolation, secant steps and bisection, with the same tolerance rule
``|x - x*| <= xtol + rtol |x*|`` (as a half-bracket of ``(xtol + rtol |x|)/2``).
The derived requirements (:mod:`evbook.physics.derive`) call it a few hundred
times a build; importing ``scipy.optimize`` for it would cost about 0.4 s of
every ``evbook build`` and ``evbook check``. ``tests/test_solvers.py`` checks
it against scipy (the independent implementation) and closed forms.

Reference: R. P. Brent, *Algorithms for Minimization without Derivatives*
(1973), ch. 4.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

#: Machine epsilon of a float.
EPS = sys.float_info.epsilon


class NoSignChange(ValueError):
    """The two ends of the bracket given to :func:`brentq` have the same sign."""


class NotConverged(RuntimeError):
    """:func:`brentq` did not reach the tolerance within its iterations."""


def brentq(f: Callable[[float], float], a: float, b: float, xtol: float = 2e-12,
           rtol: float = 4 * EPS, maxiter: int = 100) -> float:
    """A root of ``f`` in the bracket ``[a, b]`` by Brent's method.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``, continuous on ``[a, b]``, with ``f(a)`` and ``f(b)``
        of opposite signs (or one of them zero).
    a, b : float
        The bracket (either order).
    xtol, rtol : float
        The root is returned when it is known within ``xtol + rtol |x|``
        (``xtol > 0``, ``rtol >= 4 eps``, as in scipy).
    maxiter : int
        Iterations before :class:`NotConverged` is raised.

    Returns
    -------
    float
        The root.

    Raises
    ------
    NoSignChange
        ``f(a)`` and ``f(b)`` have the same sign.
    NotConverged
        ``maxiter`` iterations did not reach the tolerance.
    """
    if not xtol > 0:
        raise ValueError(f"xtol must be positive, not {xtol!r}")
    if not rtol >= 4 * EPS:
        raise ValueError(f"rtol must be at least 4 eps = {4 * EPS:.3g}, not {rtol!r}")
    xpre, xcur = float(a), float(b)
    fpre, fcur = float(f(xpre)), float(f(xcur))
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise NoSignChange(f"f({xpre:.17g}) = {fpre:.6g} and f({xcur:.17g}) = {fcur:.6g} have the same sign")
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:                                      # secant (interpolate)
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:                                                 # inverse quadratic (extrapolate)
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry                           # a good short step
            else:
                spre = scur = sbis                                # bisect
        else:
            spre = scur = sbis                                    # bisect
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = float(f(xcur))
    raise NotConverged(f"brentq: no convergence in {maxiter} iterations (bracket [{a:.17g}, {b:.17g}])")


# Dormand-Prince 5(4): nodes C, stages A, 5th-order weights B, error weights E (5th minus 4th order, with
# the FSAL stage last) and the dense-output matrix P (Shampine's quartic; the coefficients of scipy's RK45).
