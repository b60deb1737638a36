"""Dormand-Prince 5(4) for the tests' independent 0-60 mph integration in time (tests/_time_oracle.py).

The explicit Runge-Kutta 5(4) pair of Dormand and Prince (1980), the method of
MATLAB's ``ode45`` (the paper's Simulink model) and of scipy's
``solve_ivp(method="RK45")``: the same Butcher tableau, error estimate,
step-size control (safety 0.9, factors 0.2-10, exponent -1/5), initial step
(Hairer, Norsett, Wanner, Sec. II.4), quartic dense output (Shampine 1986) and
terminal event located by :func:`evbook.physics.solvers.brentq` on the dense
output. ``tests/test_solvers.py`` checks it against scipy.

References: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta
formulae", J. Comput. Appl. Math. 6 (1980) 19-26; L. F. Shampine, "Some
Practical Runge-Kutta Formulas", Math. Comp. 46 (1986) 135-150; E. Hairer,
S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I* (1993),
Sec. II.4.
"""

from __future__ import annotations

import math
from bisect import bisect_left
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from evbook.physics.solvers import EPS, brentq


_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0)
_A = ((),
      (1 / 5,),
      (3 / 40, 9 / 40),
      (44 / 45, -56 / 15, 32 / 9),
      (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
      (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656))
_B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84)
_E = (-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40)
_P = ((1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432),
      (0.0, 0.0, 0.0, 0.0),
      (0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799),
      (0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072),
      (0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632),
      (0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844),
      (0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423))
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
_EXPONENT = -1 / 5                     # -1/(error estimator order + 1)


def _rms(values) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values))


@dataclass
class DenseOutput:
    """The solution between the steps of an integration: the quartic of each step.

    Call it with an array of times (inside ``[ts[0], ts[-1]]``) for an array
    ``(n_states, n_times)``, or with a float for a tuple of the states.
    """

    ts: list                           # step times t_0 < t_1 < ... (the last one may be an event)
    y_old: list = field(default_factory=list)     # state at the start of each step
    h: list = field(default_factory=list)         # each step's length [time]
    q: list = field(default_factory=list)         # each step's Q = K^T P, as n_states rows of 4

    def _segment(self, t: float) -> int:
        return min(max(bisect_left(self.ts, t) - 1, 0), len(self.h) - 1)

    def at(self, t: float) -> tuple:
        """The state at one time ``t``."""
        k = self._segment(t)
        x = (t - self.ts[k]) / self.h[k]
        x2 = x * x
        x3 = x2 * x
        p = (x, x2, x3, x3 * x)
        h = self.h[k]
        return tuple(y0 + h * (r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + r[3] * p[3])
                     for y0, r in zip(self.y_old[k], self.q[k]))

    def __call__(self, t):
        if np.ndim(t) == 0:
            return self.at(float(t))
        t = np.asarray(t, dtype=float)
        ts = np.asarray(self.ts)
        idx = np.clip(np.searchsorted(ts, t, side="left") - 1, 0, len(self.h) - 1)
        h = np.asarray(self.h)[idx]
        x = (t - ts[idx]) / h
        p = np.cumprod(np.tile(x, (4, 1)), axis=0)                   # x, x^2, x^3, x^4: (4, m)
        q = np.asarray(self.q)[idx]                                  # (m, n, 4)
        y_old = np.asarray(self.y_old)[idx]                          # (m, n)
        return (y_old + h[:, None] * np.einsum("mnk,km->mn", q, p)).T


@dataclass
class Solution:
    """Outcome of :func:`dormand_prince`.

    Attributes
    ----------
    success : bool
        False when the step size fell below the spacing of floats.
    message : str
    t, y : float, tuple
        The last time and state: the event's, when the event ended the run, else ``t_bound``'s.
    event : bool
        True when the terminal event ended the run.
    sol : DenseOutput
        The solution between ``t0`` and ``t``.
    nfev : int
        Evaluations of the right-hand side.
    """

    success: bool
    message: str
    t: float
    y: tuple
    event: bool
    sol: DenseOutput
    nfev: int


def _initial_step(rhs, t0, y0, f0, t_bound, rtol, atol) -> float:
    """Hairer, Norsett, Wanner Sec. II.4 (scipy's ``select_initial_step`` for order 4)."""
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    scale = [atol + abs(y) * rtol for y in y0]
    d0 = _rms([y / s for y, s in zip(y0, scale)])
    d1 = _rms([f / s for f, s in zip(f0, scale)])
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, interval)
    y1 = [y + h0 * f for y, f in zip(y0, f0)]
    f1 = rhs(t0 + h0, y1)
    d2 = _rms([(b - a) / s for a, b, s in zip(f0, f1, scale)]) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1 / 5)
    return min(100 * h0, h1, interval)


def dormand_prince(rhs: Callable[[float, Sequence[float]], Sequence[float]], t0: float,
                   y0: Sequence[float], t_bound: float, *, rtol: float, atol: float,
                   event: Callable[[float, Sequence[float]], float] | None = None) -> Solution:
    """Integrate ``y' = rhs(t, y)`` forward from ``(t0, y0)`` with the Dormand-Prince 5(4) pair.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y) -> sequence of floats`` (the state's time derivative), ``y`` a sequence of floats.
    t0, t_bound : float
        Start and end of the interval (``t_bound > t0``) [the unit of time].
    y0 : sequence of float
        The state at ``t0``.
    rtol, atol : float
        The local error of each step is kept below ``atol + rtol |y|`` (RMS over the states).
    event : callable, optional
        ``event(t, y) -> float``; the run ends where it rises through zero
        (from ``<= 0`` to ``>= 0`` over a step), located by :func:`brentq` on
        the dense output to 4 eps.

    Returns
    -------
    Solution
    """
    y = [float(v) for v in y0]
    n = len(y)
    t = float(t0)
    f = list(rhs(t, y))
    nfev = 1
    h_abs = _initial_step(rhs, t, y, f, t_bound, rtol, atol)
    nfev += 1
    dense = DenseOutput([t])
    g = event(t, y) if event is not None else None
    A, C, B, E = _A, _C, _B, _E
    while True:
        if t == t_bound:
            return Solution(True, "the end of the interval was reached", t, tuple(y), False, dense, nfev)
        min_step = 10 * abs(math.nextafter(t, math.inf) - t)
        h_abs = min(max(h_abs, min_step), math.inf)
        rejected = False
        while True:
            if h_abs < min_step:
                return Solution(False, "the step size fell below the spacing of floats", t, tuple(y),
                                False, dense, nfev)
            t_new = t + h_abs
            if t_new - t_bound > 0:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            K = [f]
            for s in range(1, 6):
                a = A[s]
                K.append(rhs(t + C[s] * h, [y[i] + sum(K[j][i] * a[j] for j in range(s)) * h
                                            for i in range(n)]))
            y_new = [y[i] + h * sum(K[j][i] * B[j] for j in range(6)) for i in range(n)]
            f_new = list(rhs(t + h, y_new))
            nfev += 6
            K.append(f_new)
            err = _rms([sum(K[j][i] * E[j] for j in range(7)) * h / (atol + max(abs(y[i]), abs(y_new[i])) * rtol)
                        for i in range(n)])
            if err < 1:
                factor = _MAX_FACTOR if err == 0 else min(_MAX_FACTOR, _SAFETY * err ** _EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(_MIN_FACTOR, _SAFETY * err ** _EXPONENT)
            rejected = True
        dense.ts.append(t_new)
        dense.y_old.append(y)
        dense.h.append(h)
        dense.q.append([[sum(K[j][i] * _P[j][k] for j in range(7)) for k in range(4)] for i in range(n)])
        t_old, t, y, f = t, t_new, y_new, f_new
        if event is not None:
            g_new = event(t, y)
            if g <= 0 <= g_new:
                root = brentq(lambda s: event(s, dense.at(s)), t_old, t, xtol=4 * EPS, rtol=4 * EPS)
                y_root = dense.at(root)
                if root == t_old and len(dense.ts) > 2:         # the root is the step's start: drop the step
                    for part in (dense.ts, dense.y_old, dense.h, dense.q):
                        part.pop()
                else:
                    dense.ts[-1] = root
                return Solution(True, "the event was reached", root, y_root, True, dense, nfev)
            g = g_new
