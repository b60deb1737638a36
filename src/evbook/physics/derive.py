"""Component requirements derived from vehicle requirements (paper Secs. II-III).

The paper's point is to translate vehicle-level requirements (a 0-60 mph
time, a maximum cruise speed) into requirements on the components: motor
power and torque, battery power and current, gear reduction. The forward
models answer "does this candidate meet the requirement?"
(:func:`evbook.physics.steady.steady_state`, :func:`evbook.physics.dynamics.simulate_zero_to_sixty`);
this module inverts them:

* the smallest battery power, and the smallest scale on the motor's torque
  curve, that meet the 0-60 mph target (root finding on the dynamic model,
  eqs. 17-23), or, when none can, the best time reachable and why;
* the window of gear ratios that meets the 0-60 target while keeping the motor
  within its speed limit at the maximum cruise speed;
* the full-throttle top speed, where the available tractive force meets the
  road load (eqs. 1-4, 21-23);
* gradeability: the steepest grade held at a speed and the steepest grade the
  vehicle can start on from rest;
* the rated (continuous, from the cruise speed, eq. 4) and peak (from the
  0-60 run) motor and battery values, as a supplier reads them.

:func:`derive_requirements` computes all of them for the workbook writer.

SI units inside (W, N*m, rad/s, m/s, rad); the only exceptions are grades,
which are also given as slopes in percent (100 tan(theta)) because that is
how road grades are specified. Roots are found with Brent's method
(:func:`evbook.physics.solvers.brentq`); scipy's bounded minimiser is imported
inside the one function that needs it.

Reference: "Requirement Development for Electrical Vehicles Using Simulation
Tools" (the paper in ``shared/seed``); T. D. Gillespie, *Fundamentals of
Vehicle Dynamics*, SAE, 1992 (the paper's ref. [6]).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .dynamics import (
    MAX_TIME,
    SIXTY_MPH,
    ZeroToSixtyResult,
    available_motor_torque,
    cg_to_front_axle,
    motor_efficiency,
    motor_max_torque,
    motor_speed,
    power_limited_force,
    simulate_zero_to_sixty,
    traction_limit_front,
    traction_limit_rear,
    tractive_force,
)
from .energy import total_mass
from . import coastdown, solvers
from .roadload import aerodynamic_lift
from .steady import steady_state

#: Relative tolerance of the derived 0-60 values (battery power, torque
#: scale, gear-ratio edges): the root finders work on the logarithm of the
#: value with this absolute tolerance, i.e. 1e-5 relative (the brief asks for
#: 0.1 % or better). Near the root dt/dln(x) is of order 1 s for the F-150,
#: so the 0-60 time at the derived value is within ~1e-5 s of the target,
#: two orders below the 1 ms the tests ask for.
XTOL = 1e-5

#: Factor above the computed saturation value (battery power or torque scale
#: beyond which the 0-60 time no longer changes): the saturation is the
#: maximum over a speed grid, and the margin covers what the grid misses
#: between its points. Harmless: the time is constant beyond saturation.
SATURATION_MARGIN = 1.05

#: Points of the speed grids used for saturation values and the top speed.
GRID_POINTS = 2001

#: Log-spaced gear ratios sampled for the gear-ratio window.
GEAR_SAMPLES = 12


# ---------------------------------------------------------------------------
# Small helpers
# ---------------------------------------------------------------------------
def slope_percent(grade):
    """Road slope in percent from the incline angle.

    Parameters
    ----------
    grade : float or array
        theta [rad].

    Returns
    -------
    100 tan(theta) [%].
    """
    return 100.0 * np.tan(grade)


def scaled_motor(motor, torque_scale):
    """The motor with its torque column multiplied by ``torque_scale``.

    Parameters
    ----------
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.
    torque_scale : float
        Factor on every torque of the table [-].

    Returns
    -------
    evbook.io.inputs.MotorCurve
        Same speeds, efficiencies and units; torques times ``torque_scale``.
    """
    rows = tuple((w, t * torque_scale, e) for w, t, e in motor.rows)
    return dataclasses.replace(motor, rows=rows)


def motor_speed_limit_vehicle_speed(si, motor):
    """Vehicle speed at which the motor reaches its last table speed.

    Parameters
    ----------
    si : dict
        SI inputs; uses ``drivetrain_gear_ratio`` [-], ``vehicle_wheel_radius`` [m].
    motor : evbook.io.inputs.MotorCurve
        Full-load curve; its last speed omega_max [rad/s] is the speed limit.

    Returns
    -------
    V_lim = omega_max r / G [m/s].
    """
    return motor.max_speed * si["vehicle_wheel_radius"] / si["drivetrain_gear_ratio"]


def _mass(si):
    return total_mass(si["vehicle_mass"], si["battery_mass"])


def road_load_force(si, speed, grade):
    """Road load at a steady speed on a grade (paper eqs. 1-3).

    Parameters
    ----------
    si : dict
        SI inputs: ``vehicle_mass``, ``battery_mass`` [kg],
        ``environment_gravity`` [m/s^2], ``environment_air_density`` [kg/m^3],
        ``vehicle_drag_coefficient``, ``vehicle_frontal_area`` [m^2],
        ``vehicle_rolling_resistance_coefficient`` (or the measured
        ``vehicle_road_load_*``, :mod:`evbook.physics.coastdown`).
    speed : float or array
        V [m/s].
    grade : float or array
        theta [rad], positive uphill.

    Returns
    -------
    D_A + R_x + W sin(theta) [N].

    Notes
    -----
    Eqs. 1 (W_x), 2 (D_A), 3 (R_x = f_r W, with the static weight as in the
    paper and in :mod:`evbook.physics.roadload`). Eq. 17 with a = 0.
    """
    return coastdown.steady_road_load(si, speed, _mass(si), grade)                        # eqs. 1-3


def tractive_forces(si, motor, speed, grade):
    """The pieces of the full-throttle tractive force at a speed and grade.

    Parameters
    ----------
    si : dict
        SI inputs, as for :func:`evbook.physics.dynamics.simulate_zero_to_sixty`
        (the grade is taken from ``grade``, not ``environment_grade``).
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.
    speed : float or array
        V [m/s], >= 0.
    grade : float or array
        theta [rad], positive uphill.

    Returns
    -------
    dict of arrays
        ``table_force`` G T_max(omega) / r and ``power_limited_force``
        G min(T_max, P_b,max eff / omega) / r (eq. 21) [N]; ``traction_limit``
        F_xmax (eq. 23 or its front analogue, at ``grade``) [N];
        ``tractive_force`` the smaller of the two [N]; ``motor_speed`` omega
        [rad/s]; ``motor_efficiency`` [-].

    Notes
    -----
    Eq. 23 holds at any acceleration and grade (the grade and inertia terms of
    eq. 20 cancel against eq. 17, see :func:`evbook.physics.dynamics.traction_limit_rear`),
    so it is also the limit in steady state. The torque is zero beyond the
    motor's last table speed.
    """
    mass = _mass(si)
    g = si["environment_gravity"]
    gear, radius = si["drivetrain_gear_ratio"], si["vehicle_wheel_radius"]
    omega = motor_speed(np.asarray(speed, dtype=float), gear, radius)
    table = motor_max_torque(omega, motor.speed, motor.torque)
    torque = available_motor_torque(omega, motor.speed, motor.torque, motor.efficiency, si["battery_max_power"])
    rho, area = si["environment_air_density"], si["vehicle_frontal_area"]
    drag = coastdown.speed_dependent_force(si, speed)                                   # eq. 2 (D_A)
    lift = aerodynamic_lift(rho, speed, si["vehicle_lift_coefficient"], area)
    wheelbase = si["vehicle_wheelbase"]
    limit_fn = traction_limit_rear if si["vehicle_driven_axle"] == "rear" else traction_limit_front
    limit = limit_fn(si["environment_road_friction_coefficient"], mass, g, grade, drag, lift,
                     coastdown.rolling_resistance(si, mass),
                     wheelbase, cg_to_front_axle(wheelbase, si["vehicle_front_weight_fraction"]),
                     si["vehicle_cg_height"], si["vehicle_drag_height"])
    eta_g = si.get("drivetrain_gear_efficiency", 1.0)           # optional (issue 12): F = eta_g G T / r
    force_power = power_limited_force(torque, gear, radius) * eta_g
    return dict(table_force=power_limited_force(table, gear, radius) * eta_g, power_limited_force=force_power,
                traction_limit=limit, tractive_force=tractive_force(force_power, limit), motor_speed=omega,
                motor_efficiency=motor_efficiency(omega, motor.speed, motor.efficiency))


def available_tractive_force(si, motor, speed, grade):
    """Full-throttle tractive force at a speed and grade (paper eqs. 21-23).

    Parameters
    ----------
    si, motor, speed, grade
        As for :func:`tractive_forces`.

    Returns
    -------
    F_x = min(G T / r, F_xmax) [N], with T the motor's table torque capped by
    the battery power limit (zero beyond the motor's speed limit).
    """
    return tractive_forces(si, motor, speed, grade)["tractive_force"]


def _limited_by(forces, motor=None):
    """Words for what sets the tractive force (scalar ``tractive_forces`` output)."""
    if motor is not None and float(forces["motor_speed"]) > motor.max_speed:
        return "motor speed limit"
    if float(forces["traction_limit"]) < float(forces["power_limited_force"]):
        return "traction"
    if float(forces["power_limited_force"]) < float(forces["table_force"]):
        return "battery power"
    return "motor torque"


# ---------------------------------------------------------------------------
# 0-60 mph: minimum battery power and torque scale
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class ZeroToSixtyRequirement:
    """Smallest value of one design variable that meets the 0-60 mph target.

    Attributes
    ----------
    quantity : str
        ``"battery_max_power"`` or ``"torque_scale"``.
    unit : str
        Unit of ``value`` and ``saturation`` (``"W"`` or ``"-"``).
    target : float
        The 0-60 mph requirement t_60 [s].
    feasible : bool
        Whether some value meets the target.
    value : float
        The smallest value meeting it (within :data:`XTOL` relative); nan
        when infeasible.
    time : float
        0-60 time at ``value`` [s] (the target within ~1e-5 s); nan when
        infeasible.
    best_time : float
        0-60 time with the variable so large that it no longer limits (only
        the traction, the motor's speed limit and the other variable hold)
        [s]; nan when 60 mph cannot be reached at all.
    saturation : float
        A value at and above which the 0-60 time no longer changes.
    text : str
        The outcome in words (the workbook shows it).
    evaluations : int
        Number of 0-60 simulations run.
    run : ZeroToSixtyResult or None
        The run at ``value`` (feasible) or at ``saturation`` (infeasible).
    """

    quantity: str
    unit: str
    target: float
    feasible: bool
    value: float
    time: float
    best_time: float
    saturation: float
    text: str
    evaluations: int
    run: ZeroToSixtyResult | None = field(default=None, repr=False, compare=False)


class _Runs:
    """0-60 runs of one family of candidates, x -> (si, motor), cached by ln x.

    The root finders work on u = ln x; the cache keys are the floats they
    pass, so a bracket end that was already simulated costs nothing.
    """

    def __init__(self, make, target):
        self.make = make
        self.target = target
        # Runs slower than this are cut short: only their sign matters.
        self.max_time = max(2.0 * target, target + 5.0)
        self.full_time = max(MAX_TIME, 2.0 * target)
        self.cache: dict = {}
        self.count = 0                                   # simulations run

    def run(self, u, full=False):
        """The run at x = exp(u); ``full``: with the full horizon, for a time
        that is reported (not only compared with the target)."""
        cached = self.cache.get(u)
        if cached is None or (full and not cached.reached and cached.end_time < self.full_time):
            si, motor = self.make(math.exp(u))
            self.cache[u] = simulate_zero_to_sixty(si, motor,
                                                   max_time=self.full_time if full else self.max_time)
            self.count += 1
        return self.cache[u]

    def time(self, u):
        """0-60 time [s], capped at the horizon (= horizon when not reached).

        The capped time is continuous in the variable (t rises to the horizon
        continuously as the variable falls towards the value that just stalls
        below 60 mph), so brentq sees a continuous function.
        """
        r = self.run(u)
        return min(r.time_to_60, self.max_time) if r.reached else self.max_time

    def excess(self, u):
        return self.time(u) - self.target

    def seed(self, x, result):
        """Store a run already simulated at x (with the default horizon)."""
        if result is not None:
            self.cache[math.log(x)] = result


def _smallest_meeting(runs, lo, hi, xtol):
    """Smallest x in [lo, hi] with t(x) <= target, for t non-increasing in x.

    ``t(hi) <= target`` must hold. ``lo`` is a lower bound from physics; if it
    meets the target anyway (a bound that does not hold, e.g. downhill), it is
    divided by 4 until it does not. Returns (x, u = ln x).
    """
    u_hi = math.log(hi)
    u_lo = math.log(min(lo, hi))
    for _ in range(60):
        if runs.excess(u_lo) > 0.0:
            break
        u_lo -= math.log(4.0)
    else:
        return math.exp(u_lo), u_lo                      # meets the target at any value tried
    if runs.excess(u_hi) > 0.0:
        raise ValueError("the upper bracket does not meet the target")
    u = solvers.brentq(runs.excess, u_lo, u_hi, xtol=xtol)
    return math.exp(u), u


def _speeds_to_sixty(si, motor):
    """Speed grid [0, 60 mph] with the motor-table breakpoints [m/s]."""
    grid = np.linspace(0.0, SIXTY_MPH, GRID_POINTS)
    rows = np.asarray(motor.speed) * si["vehicle_wheel_radius"] / si["drivetrain_gear_ratio"]
    return np.union1d(grid, rows[(rows > 0) & (rows < SIXTY_MPH)])


def _limits_words(run, other):
    share = run.traction_limited_share
    if share >= 0.9995:
        return "the tyres' traction limits the whole run"
    if share > 0.0:
        return f"the tyres' traction limits {share:.0%} of the run and {other} the rest"
    return f"{other} limits the whole run"


def _infeasible(quantity, unit, target, best, saturation, sat_run, evaluations, what, other):
    if not sat_run.reached:
        text = f"infeasible: even with unlimited {what}, {sat_run.reason}"
    else:
        text = (f"infeasible: even with unlimited {what} the best 0-60 mph time is {best:.4g} s, "
                f"above the {target:g} s target; {_limits_words(sat_run, other)}")
    return ZeroToSixtyRequirement(quantity, unit, target, False, math.nan, math.nan, best, saturation, text,
                                  evaluations, sat_run)


def zero_to_sixty_required_battery_power(si, motor, *, xtol=XTOL, candidate_run=None):
    """Smallest battery power that meets the 0-60 mph target with this motor.

    Parameters
    ----------
    si : dict
        SI inputs (:attr:`evbook.io.inputs.Inputs.si`); the target is
        ``requirements_zero_to_sixty`` [s]; ``battery_max_power`` [W] is the
        candidate's value (used only as a bracket end when it meets the target).
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.
    xtol : float
        Tolerance on ln(P) [-], i.e. relative tolerance on the power.
    candidate_run : ZeroToSixtyResult, optional
        ``simulate_zero_to_sixty(si, motor)`` if already computed (saves a run).

    Returns
    -------
    ZeroToSixtyRequirement
        ``value`` is P_b,min [W]; when infeasible, ``best_time`` is the time
        with unlimited battery power and ``text`` says what limits it.

    Notes
    -----
    Monotonicity: a larger P_b,max only raises the battery cap
    P_b,max eff / omega on the motor torque, so the tractive force at every
    speed (eqs. 21-23) is not lower and, since a = a(V) (eq. 17), the 0-60 time
    is not longer. Beyond the saturation power
    P_sat = max over the run's speeds of min(T_max, F_xmax r / G) omega / eff,
    the cap never binds and the time is constant: that time is the best one
    (motor torque curve and traction only). It is computed first; if it
    misses the target, no battery power can meet it.

    Bracket: lower end max(P_kin, P_hold), both necessary conditions:
    P_kin = m V_60^2 / (2 t_60 eff_max) (the kinetic energy at 60 mph must be
    delivered within t_60 at a motor power of at most P_b,max eff_max, with
    the road load only adding to it) and P_hold = (D_A + R_x + W_x) V_60 / eff
    at 60 mph (below it the acceleration is negative at 60 mph, eq. 17 with
    a = 0 and eq. 4). Upper end: the candidate's power if it meets the target,
    else P_sat. brentq on ln(P).
    """
    target = si["requirements_zero_to_sixty"]
    runs = _Runs(lambda p: (dict(si, battery_max_power=p), motor), target)
    speeds = _speeds_to_sixty(si, motor)
    grade = si["environment_grade"]
    unlimited = tractive_forces(dict(si, battery_max_power=math.inf), motor, speeds, grade)
    need = (np.minimum(unlimited["table_force"], unlimited["traction_limit"]) * speeds
            / unlimited["motor_efficiency"])                     # F V = T omega, drawn as T omega / eff
    saturation = SATURATION_MARGIN * float(np.max(need))
    if not saturation > 0.0:
        saturation = max(si["battery_max_power"], 1.0)
    sat = runs.run(math.log(saturation), full=True)
    best = sat.time_to_60 if sat.reached else math.nan
    if not best <= target:                               # False for nan
        return _infeasible("battery_max_power", "W", target, best, saturation, sat, runs.count,
                           "battery power", "the motor's torque curve")
    hi = saturation
    if candidate_run is not None:
        runs.seed(si["battery_max_power"], candidate_run)
    cand = si["battery_max_power"]
    if cand < saturation and runs.excess(math.log(cand)) <= 0.0:
        hi = cand
    mass = _mass(si)
    eff_max = float(np.max(motor.efficiency))
    p_kin = 0.5 * mass * SIXTY_MPH**2 / (target * eff_max)
    eff60 = float(motor_efficiency(motor_speed(SIXTY_MPH, si["drivetrain_gear_ratio"], si["vehicle_wheel_radius"]),
                                   motor.speed, motor.efficiency))
    p_hold = float(road_load_force(si, SIXTY_MPH, grade)) * SIXTY_MPH / eff60
    lo = max(p_kin, p_hold)
    if not lo > 0.0:
        lo = hi / 4.0
    value, u = _smallest_meeting(runs, lo, hi, xtol)
    run = runs.run(u)
    time = runs.time(u)
    text = f"{value / 1000:.4g} kW meets the {target:g} s target ({time:.3f} s)"
    return ZeroToSixtyRequirement("battery_max_power", "W", target, True, value, time, best, saturation, text,
                                  runs.count, run)


def zero_to_sixty_required_torque_scale(si, motor, *, xtol=XTOL, candidate_run=None):
    """Smallest factor on the motor's torque curve that meets the 0-60 target.

    Parameters
    ----------
    si : dict
        SI inputs; the target is ``requirements_zero_to_sixty`` [s]; the
        battery power ``battery_max_power`` [W] stays as given.
    motor : evbook.io.inputs.MotorCurve
        Full-load curve; its torque column is scaled (speeds, efficiencies
        and the speed limit unchanged).
    xtol : float
        Tolerance on ln(scale) [-].
    candidate_run : ZeroToSixtyResult, optional
        ``simulate_zero_to_sixty(si, motor)`` (scale 1) if already computed.

    Returns
    -------
    ZeroToSixtyRequirement
        ``value`` is the scale s_min [-]; the torque curve a supplier must meet
        is s_min times the given one. When infeasible, ``best_time`` is the
        time with an unlimited torque curve.

    Notes
    -----
    Monotonicity: the available torque min(s T_max, P_b,max eff / omega) does
    not fall as s grows, so neither does the force (eqs. 21-23): the time is
    not longer. It stops improving where s T_max exceeds both the battery cap
    and the traction limit at every speed of the run (s_sat, the maximum of
    min(battery cap, F_xmax r / G) / T_max over the speeds; the cap is
    unbounded at rest, so near rest only traction saturates). The time at
    s_sat is the best one (battery power and traction only).

    Bracket: lower end max(s_kin, s_hold) with s_kin = m V_60 r / (t_60 G T_peak)
    (the net force never exceeds G s T_peak / r, so t >= m V_60 / that) and
    s_hold = (D_A + R_x + W_x) r / (G T_max(omega_60)) (below it the table torque
    cannot hold 60 mph). Upper end 1 if the given motor meets the target, else
    s_sat. brentq on ln(s).
    """
    target = si["requirements_zero_to_sixty"]
    runs = _Runs(lambda s: (si, scaled_motor(motor, s)), target)
    speeds = _speeds_to_sixty(si, motor)
    grade = si["environment_grade"]
    f = tractive_forces(si, motor, speeds, grade)
    gear, radius = si["drivetrain_gear_ratio"], si["vehicle_wheel_radius"]
    omega = f["motor_speed"]
    with np.errstate(divide="ignore", invalid="ignore"):
        cap_force = np.where(omega > 0, gear / radius * si["battery_max_power"] * f["motor_efficiency"]
                             / np.where(omega > 0, omega, 1.0), np.inf)
        ratio = np.minimum(cap_force, f["traction_limit"]) / f["table_force"]
    ratio = ratio[(f["table_force"] > 0) & np.isfinite(ratio)]
    saturation = SATURATION_MARGIN * float(np.max(ratio)) if ratio.size else 1.0
    if not saturation > 0.0:
        saturation = 1.0
    sat = runs.run(math.log(saturation), full=True)
    best = sat.time_to_60 if sat.reached else math.nan
    if not best <= target:                               # False for nan
        return _infeasible("torque_scale", "-", target, best, saturation, sat, runs.count,
                           "motor torque", "the battery power")
    hi = saturation
    if candidate_run is not None:
        runs.seed(1.0, candidate_run)
    if 1.0 < saturation and runs.excess(0.0) <= 0.0:
        hi = 1.0
    mass = _mass(si)
    t_peak = float(np.max(motor.torque))
    s_kin = mass * SIXTY_MPH * radius / (target * gear * t_peak)
    t60 = float(motor_max_torque(motor_speed(SIXTY_MPH, gear, radius), motor.speed, motor.torque))
    s_hold = float(road_load_force(si, SIXTY_MPH, grade)) * radius / (gear * t60) if t60 > 0 else 0.0
    lo = max(s_kin, s_hold)
    if not lo > 0.0:
        lo = hi / 4.0
    value, u = _smallest_meeting(runs, lo, hi, xtol)
    time = runs.time(u)
    text = (f"torque scale {value:.4g} (peak {value * t_peak:.4g} N*m) meets the {target:g} s target "
            f"({time:.3f} s)")
    return ZeroToSixtyRequirement("torque_scale", "-", target, True, value, time, best, saturation, text,
                                  runs.count, runs.run(u))


# ---------------------------------------------------------------------------
# Gear ratio window
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class GearRatioWindow:
    """Gear ratios that meet the 0-60 target within the motor's speed limit.

    Attributes
    ----------
    feasible : bool
        Whether the window is non-empty.
    gear_ratio_min, gear_ratio_max : float
        Window edges [-]; nan when empty.
    gear_ratio_speed_limit : float
        G_max_speed = omega_max r / V_cruise [-], the largest ratio that keeps
        the motor within its speed limit at the maximum cruise speed.
    upper_limited_by : str
        ``"motor speed at cruise"`` (the upper edge is G_max_speed),
        ``"motor speed at 60 mph"`` (cruise below 60 mph), ``"0-60 time"``,
        or ``""`` when empty.
    best_gear_ratio, best_time : float
        The sampled (or, when no sample meets the target, minimised) ratio with
        the shortest 0-60 time [-] and that time [s].
    text : str
        The window in words.
    evaluations : int
        Number of 0-60 simulations run.
    """

    feasible: bool
    gear_ratio_min: float
    gear_ratio_max: float
    gear_ratio_speed_limit: float
    upper_limited_by: str
    best_gear_ratio: float
    best_time: float
    text: str
    evaluations: int


def gear_ratio_speed_limit(si, motor):
    """Largest gear ratio keeping the motor within its speed limit at cruise.

    Parameters
    ----------
    si : dict
        SI inputs: ``requirements_cruise_speed`` [m/s], ``vehicle_wheel_radius`` [m].
    motor : evbook.io.inputs.MotorCurve
        Full-load curve; omega_max is its last speed [rad/s].

    Returns
    -------
    G_max_speed = omega_max r / V_cruise [-].

    Notes
    -----
    omega = G V / r (the paper's G_4 of Fig. 7); the motor has no torque
    beyond its last table speed.
    """
    return motor.max_speed * si["vehicle_wheel_radius"] / si["requirements_cruise_speed"]


def gear_ratio_window(si, motor, *, xtol=XTOL, samples=GEAR_SAMPLES):
    """Gear ratios that meet the 0-60 target and keep the motor within its speed limit.

    Parameters
    ----------
    si : dict
        SI inputs; the target is ``requirements_zero_to_sixty`` [s], the speed
        limit applies at ``requirements_cruise_speed`` [m/s];
        ``drivetrain_gear_ratio`` is replaced by each trial ratio.
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.
    xtol : float
        Tolerance on ln(G) of the edges [-].
    samples : int
        Log-spaced ratios sampled before refining the edges.

    Returns
    -------
    GearRatioWindow

    Notes
    -----
    t_60(G) is generally U-shaped: a small G gives a weak force G T / r
    (eq. 21), a large G drives the motor into its constant-power region and
    towards its speed limit (with no torque beyond it; at G >= omega_max r / V_60
    60 mph is never reached). The window is {G : t_60(G) <= target} intersected
    with G <= G_max_speed = omega_max r / V_cruise.

    Search range: from G_kin = m V_60 r / (t_60 T_peak) (the net force never
    exceeds G T_peak / r, so every smaller G is too slow; halved until a ratio
    too slow is found if a downhill grade breaks the bound) up to
    G_top = min(G_max_speed, just below omega_max r / V_60). ``samples``
    log-spaced ratios are simulated; the feasible run around the fastest
    sample is taken (the feasible set is assumed to be one interval, as for a
    U-shape) and each inner edge is refined with brentq on ln(G). An edge at
    G_top is the speed limit itself. When no sample meets the target, t_60 is
    minimised (bounded Brent on ln G) between the fastest sample's
    neighbours before the window is declared empty.
    """
    target = si["requirements_zero_to_sixty"]
    runs = _Runs(lambda g: (dict(si, drivetrain_gear_ratio=g), motor), target)
    radius = si["vehicle_wheel_radius"]
    g_speed = gear_ratio_speed_limit(si, motor)
    g_sixty = motor.max_speed * radius / SIXTY_MPH * (1.0 - 1e-9)
    if g_speed <= g_sixty:
        g_top, top_words = g_speed, "motor speed at cruise"
    else:
        g_top, top_words = g_sixty, "motor speed at 60 mph"
    g_kin = _mass(si) * SIXTY_MPH * radius / (target * float(np.max(motor.torque)))
    g_lo = min(g_kin, 0.5 * g_top)
    us = list(np.linspace(math.log(g_lo), math.log(g_top), samples))
    for _ in range(30):                          # the bound fails only downhill
        if runs.excess(us[0]) > 0.0:
            break
        us.insert(0, us[0] - math.log(2.0))
    times = np.array([runs.time(u) for u in us])
    k = int(np.argmin(times))
    best_u, best_t = us[k], float(times[k])
    if best_t > target and 0 < k < len(us) - 1:   # a narrow window between samples?
        from scipy.optimize import minimize_scalar   # rare: scipy's import is not paid by every build

        res = minimize_scalar(runs.time, bounds=(us[k - 1], us[k + 1]), method="bounded",
                              options={"xatol": xtol})
        u_min = float(res.x)
        if runs.time(u_min) < best_t:
            us = sorted(us + [u_min])
            times = np.array([runs.time(u) for u in us])
            k = us.index(u_min)
            best_u, best_t = u_min, float(times[k])
    if best_t > target:
        best_run = runs.run(best_u, full=True)         # the time is reported: no short horizon
        reached = best_run.reached
        best_t = best_run.time_to_60
        best = f"best 0-60 mph time {best_t:.4g} s at G = {math.exp(best_u):.4g}" if reached else \
            f"60 mph is not reached at any ratio tried ({best_run.reason})"
        text = (f"empty: no gear ratio up to {g_top:.4g} (the motor's speed limit at "
                f"{'the cruise speed' if top_words.endswith('cruise') else '60 mph'}) meets the "
                f"{target:g} s target; {best}")
        return GearRatioWindow(False, math.nan, math.nan, g_speed, "", math.exp(best_u),
                               best_t if reached else math.nan, text, runs.count)
    i = k
    while i > 0 and runs.excess(us[i - 1]) <= 0.0:
        i -= 1
    j = k
    while j < len(us) - 1 and runs.excess(us[j + 1]) <= 0.0:
        j += 1
    if i == 0:                                   # even the smallest ratio tried meets the target
        g_min = math.exp(us[0])
    else:
        g_min = math.exp(solvers.brentq(runs.excess, us[i - 1], us[i], xtol=xtol))
    if j == len(us) - 1:
        g_max, upper = g_top, top_words
    else:
        g_max, upper = math.exp(solvers.brentq(runs.excess, us[j], us[j + 1], xtol=xtol)), "0-60 time"
    note = {"motor speed at cruise": " (upper end: the motor's speed limit at the cruise speed)",
            "motor speed at 60 mph": " (upper end: the motor's speed limit at 60 mph)",
            "0-60 time": " (both ends: the 0-60 time)"}[upper]
    text = f"{g_min:.4g} to {g_max:.4g}{note}"
    if np.any(times[:max(i - 1, 0)] <= target) or np.any(times[j + 2:] <= target):
        text += "; other sampled ratios outside this range also meet the target"
    return GearRatioWindow(True, g_min, g_max, g_speed, upper, math.exp(best_u), best_t, text, runs.count)


# ---------------------------------------------------------------------------
# Top speed and gradeability
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class TopSpeed:
    """Full-throttle top speed on the road of ``environment_grade``.

    Attributes
    ----------
    speed : float
        Top speed [m/s].
    limited_by : str
        ``"road load"`` (available force = road load there),
        ``"motor speed limit"``, ``"speed limiter"`` (``vehicle.top_speed_limit``, issue 12)
        or ``"cannot move"`` (speed 0).
    force_limited_by : str
        What sets the available force at the top speed: ``"traction"``,
        ``"battery power"`` or ``"motor torque"``.
    motor_limit_speed : float
        omega_max r / G [m/s].
    text : str
        In words.
    """

    speed: float
    limited_by: str
    force_limited_by: str
    motor_limit_speed: float
    text: str


def top_speed(si, motor):
    """Highest speed the vehicle reaches at full throttle (eqs. 1-3, 17, 21-23).

    Parameters
    ----------
    si : dict
        SI inputs; the grade is ``environment_grade`` [rad].
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.

    Returns
    -------
    TopSpeed

    Notes
    -----
    Eq. 17 with a = 0: the first speed from rest at which the available force
    min(G T / r, F_xmax) (T capped by the battery power) falls to the road load
    D_A + R_x + W sin(theta), found on a speed grid and refined with brentq;
    or the motor's speed limit omega_max r / G, whichever is lower. Accelerating
    from rest, the vehicle cannot pass the first such speed, so it is the top
    speed even if the force exceeds the load again higher up.
    """
    grade = si["environment_grade"]
    v_lim = float(motor_speed_limit_vehicle_speed(si, motor))
    v_in = v_lim
    while motor_speed(v_in, si["drivetrain_gear_ratio"], si["vehicle_wheel_radius"]) > motor.max_speed:
        v_in = math.nextafter(v_in, 0.0)             # the last speed with table torque
    grid = np.linspace(0.0, v_in, GRID_POINTS)

    def net(v):
        return available_tractive_force(si, motor, v, grade) - road_load_force(si, v, grade)

    values = net(grid)
    if not values[0] > 0.0:
        f = tractive_forces(si, motor, 0.0, grade)
        return TopSpeed(0.0, "cannot move", _limited_by(f), v_lim,
                        "0: the force at rest does not exceed the grade force plus rolling resistance")
    bad = np.flatnonzero(values <= 0.0)
    limiter = si.get("vehicle_top_speed_limit", math.inf)
    if bad.size == 0:
        if v_lim > limiter:
            return _limited_top_speed(si, motor, grade, v_lim, limiter)
        f = tractive_forces(si, motor, v_in, grade)
        return TopSpeed(v_lim, "motor speed limit", _limited_by(f), v_lim,
                        f"{v_lim * 3.6:.4g} km/h: the motor's speed limit ({motor.max_speed * 30 / math.pi:.5g} rpm)")
    k = int(bad[0])
    v = solvers.brentq(lambda x: float(net(x)), float(grid[k - 1]), float(grid[k]), xtol=1e-12, rtol=1e-15)
    f = tractive_forces(si, motor, v, grade)
    if v > limiter:
        return _limited_top_speed(si, motor, grade, v_lim, limiter)
    return TopSpeed(v, "road load", _limited_by(f), v_lim,
                    f"{v * 3.6:.4g} km/h: the available force ({_limited_by(f)} limited) meets the road load")


def _limited_top_speed(si, motor, grade, v_lim, limiter):
    """The top speed set by the speed limiter (``vehicle.top_speed_limit``, issue 12)."""
    f = tractive_forces(si, motor, limiter, grade)
    return TopSpeed(limiter, "speed limiter", _limited_by(f), v_lim,
                    f"{limiter * 3.6:.4g} km/h: the speed limiter (vehicle.top_speed_limit)")


@dataclass(frozen=True)
class GradeLimit:
    """The steepest grade the vehicle can hold (or start on) at one speed.

    Attributes
    ----------
    speed : float
        V [m/s] (0 for the start from rest).
    grade : float
        theta_max [rad]; nan when not even a 30 deg downhill works.
    slope : float
        100 tan(theta_max) [%].
    limited_by : str
        What sets the force at the limit: ``"traction"``, ``"battery power"``,
        ``"motor torque"``, ``"motor speed limit"`` (the speed is beyond it);
        ``""`` when nan.
    text : str
        In words.
    """

    speed: float
    grade: float
    slope: float
    limited_by: str
    text: str


def _grade_limit(si, motor, speed):
    def net(theta):
        return float(available_tractive_force(si, motor, speed, theta) - road_load_force(si, speed, theta))

    # net falls with theta for theta >= 0 (d/dtheta = -W cos - k W b sin while
    # traction limited, -W cos otherwise); below 0 only down to where
    # tan(theta) = -1/(k b), far steeper than the -30 deg tried here.
    lo, hi = (0.0, 0.5 * math.pi - 1e-9) if net(0.0) > 0.0 else (-math.pi / 6, 0.0)
    if net(lo) <= 0.0:
        return GradeLimit(speed, math.nan, math.nan, "", "cannot hold this speed even 30 deg downhill")
    if net(hi) > 0.0:
        theta = hi
    else:
        theta = solvers.brentq(net, lo, hi, xtol=1e-13, rtol=1e-15)
    limited = _limited_by(tractive_forces(si, motor, speed, theta), motor)
    slope = float(slope_percent(theta))
    return GradeLimit(speed, theta, slope, limited,
                      f"{slope:.4g} % ({math.degrees(theta):.3g} deg), {limited} limited")


def max_grade_at_speed(si, motor, speed=None):
    """Steepest grade on which the vehicle holds a speed at full throttle.

    Parameters
    ----------
    si : dict
        SI inputs; ``requirements_grade_speed`` [m/s] is the default speed.
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.
    speed : float, optional
        V [m/s].

    Returns
    -------
    GradeLimit
        The largest theta with min(G T / r, F_xmax(theta)) >= D_A + R_x + W sin(theta).

    Notes
    -----
    Eq. 17 with a = 0 on the grade theta; the traction limit (eq. 23) is
    evaluated at theta (its W b cos(theta) term); R_x = f_r W as in eq. 3.
    The excess force falls monotonically with theta >= 0, so brentq on
    [0, 90 deg) finds the limit; a vehicle that cannot hold the speed on the
    flat gets the (negative) downhill grade on which it can.
    """
    return _grade_limit(si, motor, si["requirements_grade_speed"] if speed is None else speed)


def max_start_grade(si, motor):
    """Steepest grade the vehicle can start on from rest.

    Parameters
    ----------
    si : dict
        SI inputs.
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.

    Returns
    -------
    GradeLimit
        At V = 0: the largest theta with min(G T_max(0) / r, F_xmax(theta))
        >= W sin(theta) + R_x.

    Notes
    -----
    At rest there is no aerodynamic force and the battery cap does not bind
    (no power is drawn at omega = 0), so the force is the motor's stall torque
    through the gear, G T_max(0) / r (eq. 21), or the traction limit
    mu (W b cos(theta) - R_x h) / (L - mu h) (eq. 23 at V = 0; front drive:
    mu (W c cos(theta) + R_x h) / (L + mu h)).
    """
    return _grade_limit(si, motor, 0.0)


@dataclass(frozen=True)
class Gradeability:
    """Grade limits and the gradeability requirement's check.

    Attributes
    ----------
    at_speed : GradeLimit
        Steepest grade held at ``requirements_grade_speed``.
    start : GradeLimit
        Steepest grade started on from rest.
    required_grade : float
        ``requirements_grade`` [rad].
    required_slope : float
        100 tan(required_grade) [%].
    margin : float
        at_speed.slope - required_slope [percentage points].
    passes : bool
        True when the vehicle holds the required grade at the speed (the
        Requirements sheet shows PASS/FAIL from its own formula).
    """

    at_speed: GradeLimit
    start: GradeLimit
    required_grade: float
    required_slope: float
    margin: float
    passes: bool


def gradeability(si, motor):
    """Grade limits at the gradeability speed and from rest, with the requirement's check.

    Parameters
    ----------
    si : dict
        SI inputs; ``requirements_grade_speed`` [m/s], ``requirements_grade`` [rad].
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.

    Returns
    -------
    Gradeability
    """
    at_speed = max_grade_at_speed(si, motor)
    required = si["requirements_grade"]
    req_slope = float(slope_percent(required))
    ok = bool(at_speed.grade >= required)               # False for nan
    return Gradeability(at_speed, max_start_grade(si, motor), required, req_slope,
                        at_speed.slope - req_slope, ok)


# ---------------------------------------------------------------------------
# Component requirements (rated and peak)
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class ComponentRequirements:
    """Motor and battery requirements as a supplier reads them.

    Rated values are continuous, from the maximum cruise speed (paper Sec. II,
    eq. 4); peak values are the largest of the 0-60 mph run (Sec. III). SI.

    Attributes
    ----------
    rated_motor_power : float
        Road-load power at the cruise speed, (D_A + R_x + W_x) V_cruise [W].
    rated_motor_speed : float
        omega at the cruise speed, G V_cruise / r [rad/s].
    rated_motor_torque : float
        rated_motor_power / rated_motor_speed [N*m].
    rated_battery_power : float
        rated_motor_power / eta [W] (eta: ``drivetrain_efficiency``).
    rated_battery_current : float
        rated_battery_power / U [A].
    rated_speed_within_limit : bool
        Whether rated_motor_speed <= the motor's last table speed.
    peak_motor_power, peak_motor_torque, peak_battery_power, peak_battery_current : float
        Largest T omega [W], T [N*m], T omega / eff [W] and that over U [A] of
        the full-throttle run from rest (to 60 mph, or as far as it gets).
    peak_run_reached : bool
        Whether that run reached 60 mph.
    """

    rated_motor_power: float
    rated_motor_speed: float
    rated_motor_torque: float
    rated_battery_power: float
    rated_battery_current: float
    rated_speed_within_limit: bool
    peak_motor_power: float
    peak_motor_torque: float
    peak_battery_power: float
    peak_battery_current: float
    peak_run_reached: bool


def component_requirements(si, motor, run=None):
    """Rated (cruise) and peak (0-60 mph) motor and battery values.

    Parameters
    ----------
    si : dict
        SI inputs.
    motor : evbook.io.inputs.MotorCurve
        Full-load curve (the peaks depend on it; the rated values do not).
    run : ZeroToSixtyResult, optional
        ``simulate_zero_to_sixty(si, motor)`` if already computed.

    Returns
    -------
    ComponentRequirements

    Notes
    -----
    Rated: the maximum cruise speed "is used to determine the rated power for
    batteries and motors" (paper Sec. II): motor power = road-load power at
    V_cruise (eq. 4, as :func:`evbook.physics.steady.steady_state` computes it,
    ``cruise_wheel_power``), battery power = that / eta
    (``cruise_battery_draw``), current = battery power / pack voltage (the
    paper's 69 kW / 300 V = 230 A). Rated torque = rated power / motor speed
    at cruise. Peak: the 0-60 requirement "determines the maximum outputs
    from the batteries and the motors" (Sec. III).
    """
    ss = steady_state(si)
    omega = float(motor_speed(si["requirements_cruise_speed"], si["drivetrain_gear_ratio"],
                              si["vehicle_wheel_radius"]))
    power = float(ss["cruise_wheel_power"])
    battery = float(ss["cruise_battery_draw"])
    if run is None:
        run = simulate_zero_to_sixty(si, motor)
    return ComponentRequirements(
        rated_motor_power=power, rated_motor_speed=omega, rated_motor_torque=power / omega,
        rated_battery_power=battery, rated_battery_current=battery / si["battery_voltage"],
        rated_speed_within_limit=bool(omega <= motor.max_speed),
        peak_motor_power=run.peak_motor_power, peak_motor_torque=run.peak_motor_torque,
        peak_battery_power=run.peak_battery_power, peak_battery_current=run.peak_battery_current,
        peak_run_reached=run.reached,
    )


# ---------------------------------------------------------------------------
# Everything, for the workbook
# ---------------------------------------------------------------------------
#: Units of :meth:`DerivedRequirements.to_dict` (SI, grades as slopes in %).
UNITS = {
    "zero_to_sixty_required_battery_power": "W",
    "zero_to_sixty_required_battery_power_text": "",
    "zero_to_sixty_best_time_unlimited_battery_power": "s",
    "zero_to_sixty_required_torque_scale": "-",
    "zero_to_sixty_required_torque_scale_text": "",
    "zero_to_sixty_best_time_unlimited_torque": "s",
    "gear_ratio_min": "-",
    "gear_ratio_max": "-",
    "gear_ratio_speed_limit": "-",
    "gear_ratio_window_text": "",
    "top_speed": "m/s",
    "top_speed_limited_by": "",
    "max_grade_at_speed": "%",
    "max_grade_at_speed_limited_by": "",
    "grade_speed": "m/s",
    "required_grade": "%",
    "margin_grade": "%",
    "grade_passes": "TRUE/FALSE",
    "max_start_grade": "%",
    "max_start_grade_limited_by": "",
    "rated_motor_power": "W",
    "rated_motor_speed": "rad/s",
    "rated_motor_torque": "N*m",
    "rated_battery_power": "W",
    "rated_battery_current": "A",
    "peak_motor_power": "W",
    "peak_motor_torque": "N*m",
    "peak_battery_power": "W",
    "peak_battery_current": "A",
}


@dataclass(frozen=True)
class DerivedRequirements:
    """Every derived requirement of one vehicle (see :func:`derive_requirements`)."""

    battery_power: ZeroToSixtyRequirement
    torque_scale: ZeroToSixtyRequirement
    gear_ratio: GearRatioWindow
    top_speed: TopSpeed
    gradeability: Gradeability
    components: ComponentRequirements
    candidate_run: ZeroToSixtyResult = field(repr=False, compare=False, default=None)

    @property
    def simulations(self) -> int:
        """0-60 simulations run in total."""
        return 1 + self.battery_power.evaluations + self.torque_scale.evaluations + self.gear_ratio.evaluations

    def to_dict(self) -> dict:
        """Flat values by name (units in :data:`UNITS`; nan where infeasible)."""
        p, s, g, v, gr, c = (self.battery_power, self.torque_scale, self.gear_ratio, self.top_speed,
                             self.gradeability, self.components)
        return {
            "zero_to_sixty_required_battery_power": p.value,
            "zero_to_sixty_required_battery_power_text": p.text,
            "zero_to_sixty_best_time_unlimited_battery_power": p.best_time,
            "zero_to_sixty_required_torque_scale": s.value,
            "zero_to_sixty_required_torque_scale_text": s.text,
            "zero_to_sixty_best_time_unlimited_torque": s.best_time,
            "gear_ratio_min": g.gear_ratio_min,
            "gear_ratio_max": g.gear_ratio_max,
            "gear_ratio_speed_limit": g.gear_ratio_speed_limit,
            "gear_ratio_window_text": g.text,
            "top_speed": v.speed,
            "top_speed_limited_by": v.limited_by,
            "max_grade_at_speed": gr.at_speed.slope,
            "max_grade_at_speed_limited_by": gr.at_speed.limited_by,
            "grade_speed": gr.at_speed.speed,
            "required_grade": gr.required_slope,
            "margin_grade": gr.margin,
            "grade_passes": gr.passes,
            "max_start_grade": gr.start.slope,
            "max_start_grade_limited_by": gr.start.limited_by,
            "rated_motor_power": c.rated_motor_power,
            "rated_motor_speed": c.rated_motor_speed,
            "rated_motor_torque": c.rated_motor_torque,
            "rated_battery_power": c.rated_battery_power,
            "rated_battery_current": c.rated_battery_current,
            "peak_motor_power": c.peak_motor_power,
            "peak_motor_torque": c.peak_motor_torque,
            "peak_battery_power": c.peak_battery_power,
            "peak_battery_current": c.peak_battery_current,
        }


def derive_requirements(si, motor, *, xtol=XTOL) -> DerivedRequirements:
    """Component requirements from the vehicle requirements of one input file.

    Parameters
    ----------
    si : dict
        SI inputs (:attr:`evbook.io.inputs.Inputs.si`).
    motor : evbook.io.inputs.MotorCurve
        Full-load curve.
    xtol : float
        Relative tolerance of the root-found 0-60 values [-].

    Returns
    -------
    DerivedRequirements
        Minimum battery power and torque scale for the 0-60 target, gear
        ratio window, top speed, gradeability (with PASS/FAIL against
        ``requirements_grade``), rated and peak component values.

    Notes
    -----
    About 30 0-60 simulations for the F-150 (:attr:`DerivedRequirements.simulations`),
    each a few ms: 0.1-0.2 s in all once scipy is imported. The candidate's
    own run is shared between the searches and gives the peak values.
    """
    run = simulate_zero_to_sixty(si, motor)
    return DerivedRequirements(
        battery_power=zero_to_sixty_required_battery_power(si, motor, xtol=xtol, candidate_run=run),
        torque_scale=zero_to_sixty_required_torque_scale(si, motor, xtol=xtol, candidate_run=run),
        gear_ratio=gear_ratio_window(si, motor, xtol=xtol),
        top_speed=top_speed(si, motor),
        gradeability=gradeability(si, motor),
        components=component_requirements(si, motor, run),
        candidate_run=run,
    )
