"""evbook.physics.solvers.brentq and the tests' Dormand-Prince (tests/_dp5.py) against scipy (an independent
implementation of the same algorithms) and closed forms.

The tests' integration in time (tests/_time_oracle.py) uses :func:`_dp5.dormand_prince`;
the derived requirements find roots with :func:`evbook.physics.solvers.brentq`, written for Python
floats so that a build does not import ``scipy.integrate``. They follow the
algorithms of ``scipy.integrate.solve_ivp(method="RK45")`` and
``scipy.optimize.brentq``; these tests hold them to scipy's results and to
exact solutions.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq as scipy_brentq

import _time_oracle as dynamics
from _dp5 import dormand_prince
from evbook.physics.solvers import EPS, NoSignChange, NotConverged, brentq

ROOTS = [
    (lambda x: x ** 3 - 2 * x - 5, 2.0, 3.0),                 # Wallis' cubic
    (math.cos, 0.0, 3.0),
    (lambda x: math.exp(x) - 1e-3, -10.0, 1.0),
    (lambda x: math.atan(x - 0.3) * 1e-8, -5.0, 40.0),        # tiny values, far bracket
    (lambda x: x - 1e-9, 0.0, 1.0),
    (lambda x: (x - 0.5) * abs(x - 0.5) + 1e-6 * x, -3.0, 3.0),
]


@pytest.mark.parametrize("case", range(len(ROOTS)))
@pytest.mark.parametrize("xtol", [2e-12, 1e-6, 1e-14])
def test_brentq_agrees_with_scipy(case, xtol):
    f, a, b = ROOTS[case]
    assert brentq(f, a, b, xtol=xtol) == pytest.approx(scipy_brentq(f, a, b, xtol=xtol), abs=1e-15, rel=4 * EPS)
    assert brentq(f, b, a, xtol=xtol) == pytest.approx(scipy_brentq(f, b, a, xtol=xtol), abs=1e-15, rel=4 * EPS)


def test_brentq_closed_forms_and_errors():
    assert brentq(lambda x: x * x - 2.0, 0.0, 2.0, xtol=1e-15) == pytest.approx(math.sqrt(2.0), rel=4 * EPS)
    assert brentq(lambda x: x - 3.0, 3.0, 5.0) == 3.0                 # a root at an end is returned as given
    with pytest.raises(NoSignChange):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(NotConverged):
        brentq(lambda x: -1.0 if x < 0.3 else 1.0, 0.0, 1.0, maxiter=3)      # bisection needs ~40
    with pytest.raises(ValueError):
        brentq(lambda x: x, -1.0, 1.0, rtol=EPS)


def _scipy(rhs, y0, t_end, rtol, atol, event=None):
    events = None
    if event is not None:
        def ev(t, y):
            return event(t, y)
        ev.terminal, ev.direction = True, 1.0
        events = ev
    return solve_ivp(rhs, (0.0, t_end), y0, method="RK45", rtol=rtol, atol=atol, events=events, dense_output=True)


TOLERANCES = [(1e-3, 1e-6), (1e-6, 1e-9), (1e-9, 1e-12)]


@pytest.mark.parametrize("rtol,atol", TOLERANCES)
def test_damped_oscillator_step_by_step_as_scipy(rtol, atol):
    """Same steps, same evaluations, same event and dense output as scipy's RK45, to round-off."""
    def rhs(t, y):
        return (y[1], -y[0] - 0.1 * y[1])

    def event(t, y):
        return y[0] - 0.5

    ours = dormand_prince(rhs, 0.0, (0.0, 1.0), 50.0, rtol=rtol, atol=atol, event=event)
    ref = _scipy(rhs, [0.0, 1.0], 50.0, rtol, atol, event)
    assert ours.event and ref.status == 1
    assert ours.nfev == ref.nfev
    # the same steps; their sizes agree to ~1e-9 only: the controller's err**(-1/5) amplifies the round-off
    # of the error estimate (a difference of nearly equal stage sums), not the solution's
    assert len(ours.sol.ts) == len(ref.t)
    np.testing.assert_allclose(ours.sol.ts[:-1], ref.t[:-1], rtol=1e-7, atol=1e-15)
    assert ours.t == pytest.approx(ref.t_events[0][0], rel=1e-13)
    np.testing.assert_allclose(ours.y, ref.y_events[0][0], rtol=1e-12, atol=1e-14)
    tt = np.linspace(0.0, ours.t, 41)
    np.testing.assert_allclose(ours.sol(tt), ref.sol(tt), rtol=1e-12, atol=1e-14)
    # and without the event, to the end of the interval
    ours = dormand_prince(rhs, 0.0, (0.0, 1.0), 20.0, rtol=rtol, atol=atol)
    ref = _scipy(rhs, [0.0, 1.0], 20.0, rtol, atol)
    assert not ours.event and ours.t == 20.0 and len(ours.sol.ts) == len(ref.t)
    np.testing.assert_allclose(ours.y, ref.y[:, -1], rtol=1e-11, atol=1e-13)


def test_closed_forms():
    """y' = -y: exp(-t) to the tolerance; constant force from rest: v = a t, x = a t^2 / 2 exactly (the
    5th-order formula is exact for polynomials of degree <= 5), with the event at v = 26.8 m/s."""
    sol = dormand_prince(lambda t, y: (-y[0],), 0.0, (1.0,), 5.0, rtol=1e-10, atol=1e-12)
    assert sol.y[0] == pytest.approx(math.exp(-5.0), rel=1e-8)
    tt = np.linspace(0.0, 5.0, 23)
    np.testing.assert_allclose(sol.sol(tt)[0], np.exp(-tt), rtol=1e-8)
    a = 3.7
    sol = dormand_prince(lambda t, y: (y[1], a), 0.0, (0.0, 0.0), 100.0, rtol=1e-6, atol=1e-9,
                         event=lambda t, y: y[1] - 26.8)
    assert sol.event and sol.t == pytest.approx(26.8 / a, rel=1e-14)
    assert sol.y[0] == pytest.approx(0.5 * a * sol.t ** 2, rel=1e-13)


def test_zero_to_sixty_as_with_scipy_solve_ivp(monkeypatch):
    """The paper's 0-60 model on random vehicles, once with evbook's integrator and once with scipy's
    solve_ivp (RK45) swapped in through the same segments: the times agree to round-off."""
    from vehicles import variant
    from evbook.io.loader import from_data

    def scipy_integrator(rhs, t0, y0, t_bound, *, rtol, atol, event):
        ev = _terminal(event)
        ref = solve_ivp(rhs, (t0, t_bound), list(y0), method="RK45", rtol=rtol, atol=atol, events=ev,
                        dense_output=True)
        hit = ref.t_events[0].size > 0
        t = ref.t_events[0][0] if hit else ref.t[-1]
        y = tuple(ref.y_events[0][0] if hit else ref.y[:, -1])
        return _Result(ref.success, ref.message, float(t), y, hit, ref.sol, ref.nfev)

    rng = random.Random(11)
    for _ in range(6):
        changes = {"battery__mass": f"{rng.uniform(400, 1600):.0f} lb",
                   "drivetrain__gear_ratio": round(rng.uniform(5.0, 12.0), 2),
                   "environment__road_friction_coefficient": round(rng.uniform(0.4, 1.0), 2),
                   "battery__max_power": f"{rng.uniform(60, 250):.0f} kW"}
        inp = from_data(variant(**changes))
        ours = dynamics.simulate_zero_to_sixty(inp.si, inp.motor)
        with monkeypatch.context() as m:
            m.setattr(dynamics._dp5, "dormand_prince", scipy_integrator)
            ref = dynamics.simulate_zero_to_sixty(inp.si, inp.motor)
        assert ours.reached == ref.reached, changes
        if ours.reached:
            assert ours.time_to_60 == pytest.approx(ref.time_to_60, rel=1e-12, abs=1e-12), changes
            assert ours.distance == pytest.approx(ref.distance, rel=1e-11), changes
            assert ours.traction_limited_share == pytest.approx(ref.traction_limited_share, abs=1e-12), changes


def _terminal(fn):
    def ev(t, y):
        return fn(t, y)
    ev.terminal, ev.direction = True, 1.0
    return ev


class _Result:
    def __init__(self, success, message, t, y, event, sol, nfev):
        self.success, self.message, self.t, self.y, self.event, self.sol, self.nfev = (
            success, message, t, y, event, sol, nfev)
