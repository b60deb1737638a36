"""Acceleration targets and what they require of the components (issue 12).

``requirements.acceleration`` lists targets such as 0-60 mph within 10 s,
0-100 km/h within 11 s or a rolling 50-70 mph within 5 s. For each, this
module gives the simulated time (:func:`evbook.physics.powertrain.acceleration_runs`,
eqs. 17-23 with the extensions of :mod:`evbook.powertrain`), PASS/FAIL, and
by root finding the smallest battery power and the smallest factor on every
motor's torque (and a datasheet motor's power) that meet it; also the top
speed (speed limiter, motor speed limit, or road load = tractive force) and
the gear-ratio window for a datasheet motor.

SI inside (m/s, s, W). A target is any object with ``v_from``, ``v_to`` [m/s]
and ``within`` [s] (:class:`evbook.io.powertrain_inputs.AccelerationTarget`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..io.powertrain_inputs import AccelerationTarget
from . import powertrain as pt
from .solvers import brentq

#: Relative tolerance of the derived battery power and torque scale.
XTOL = 1e-5


@dataclass(frozen=True)
class TargetResult:
    """Outcome of one target.

    Attributes
    ----------
    target : the target (``v_from``, ``v_to`` [m/s], ``within`` [s])
    time : float
        Simulated time [s] (nan when the target speed is not reached).
    status : int
        :data:`evbook.physics.powertrain.STATUS_TEXT` key.
    passed : bool
    required_battery_power : float
        Smallest battery power meeting the target [W] (nan: none does; see ``power_text``).
    required_torque_scale : float
        Smallest factor on the motors' torque meeting it [-] (nan: none does).
    power_text, scale_text : str
        Words for the two derived values (how found, or why there is none).
    traction_limited_share, peak_battery_power : float
        From the candidate's run [-], [W].
    """

    target: AccelerationTarget
    time: float
    status: int
    passed: bool
    required_battery_power: float
    required_torque_scale: float
    power_text: str
    scale_text: str
    traction_limited_share: float
    peak_battery_power: float

    @property
    def reason(self) -> str:
        return "" if self.status == pt.REACHED else pt.STATUS_TEXT[int(self.status)]


def _time(si, powertrain, target, **overrides):
    runs = pt.acceleration_runs(si, powertrain, target.v_from, target.v_to, **overrides)
    return runs


def _smallest(fn, lo, hi, target_time, xtol):
    """Smallest x in [lo, hi] with fn(x) <= target_time (fn falls with x), by bisection
    on a vectorised sweep then brentq; returns (x or nan, words)."""
    xs = np.geomspace(lo, hi, 25)
    t = fn(xs)
    ok = np.isfinite(t) & (t <= target_time)
    if not ok.any():
        best = np.nanmin(t) if np.isfinite(t).any() else math.nan
        return math.nan, best
    k = int(np.argmax(ok))
    if k == 0:
        return float(xs[0]), "at the lower end of the search"

    def g(x):
        v = float(fn(np.array([x]))[0])
        return (v if math.isfinite(v) else 1e9) - target_time

    x = brentq(g, float(xs[k - 1]), float(xs[k]), xtol=1e-12, rtol=xtol)
    # the root is where t = target; step to the side that meets it
    while g(x) > 0:
        x *= 1 + xtol
    return float(x), None


def required_battery_power(si, powertrain, target, *, xtol=XTOL):
    """Smallest battery power [W] meeting ``target`` (nan and words when none up to 100 MW does)."""
    def fn(p):
        return pt.acceleration_runs(si, powertrain, target.v_from, target.v_to,
                                    battery_max_power=np.asarray(p, dtype=float)).time

    x, info = _smallest(fn, 1e3, 1e8, target.within, xtol)
    if math.isnan(x):
        best = info
        return x, (f"not reachable by battery power alone (the motors and tyres limit; best "
                   f"{best:.3g} s)" if math.isfinite(best) else "not reachable by battery power alone")
    return x, "root of t(P_b,max) = target (brentq)"


def required_torque_scale(si, powertrain, target, *, xtol=XTOL):
    """Smallest factor on every motor's torque meeting ``target`` (nan and words when none up to 100 does)."""
    def fn(s):
        return pt.acceleration_runs(si, powertrain, target.v_from, target.v_to,
                                    motor_torque_scale=np.asarray(s, dtype=float)).time

    x, info = _smallest(fn, 1e-2, 1e2, target.within, xtol)
    if math.isnan(x):
        best = info
        return x, (f"not reachable by motor torque alone (the battery power and tyres limit; best "
                   f"{best:.3g} s)" if math.isfinite(best) else "not reachable by motor torque alone")
    return x, "root of t(torque scale) = target (brentq)"


def evaluate(si, powertrain, targets, *, xtol=XTOL):
    """Results of every target (a list of :class:`TargetResult`)."""
    out = []
    for target in targets:
        run = _time(si, powertrain, target)
        power, power_text = required_battery_power(si, powertrain, target, xtol=xtol)
        scale, scale_text = required_torque_scale(si, powertrain, target, xtol=xtol)
        time = float(run.time)
        out.append(TargetResult(
            target=target, time=time, status=int(run.status),
            passed=bool(math.isfinite(time) and time <= target.within),
            required_battery_power=power, required_torque_scale=scale, power_text=power_text,
            scale_text=scale_text, traction_limited_share=float(run.traction_limited_share),
            peak_battery_power=float(run.peak_battery_power)))
    return out


def top_speed(si, powertrain, v_max=200.0):
    """Full-throttle top speed [m/s] and what limits it.

    The smallest of the speed limiter, the motors' speed limit and the speed
    where the tractive force falls to the road load (eq. 17 with a = 0).
    """
    runs = pt.acceleration_runs(si, powertrain, 0.0, v_max)
    v = float(runs.top_speed)
    status = int(runs.status)
    words = {pt.SPEED_LIMITER: "the speed limiter", pt.MOTOR_SPEED_LIMIT: "the motors' speed limit",
             pt.STALLS: "road load = tractive force", pt.CANNOT_START: "cannot move"}.get(status, "not found")
    return v, words


def gear_ratio_max(si, powertrain):
    """Largest gear ratio keeping the fastest motor within its maximum speed at the
    cruise speed: G = omega_max r / V_cruise (exact for the hyperbola's end) [-]."""
    tops = [float(np.max(m.top_speed)) for m in (powertrain.front, powertrain.rear) if m is not None]
    return max(tops) * si["vehicle_wheel_radius"] / si["requirements_cruise_speed"]
