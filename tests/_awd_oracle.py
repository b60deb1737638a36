"""The AWD 0-60 model's forces, written in the tests from eqs. 17-23 without evbook.physics.powertrain.

One oracle for tests/test_powertrain.py (time to a speed) and tests/test_powertrain_dynamic.py (the trace in
time): the axle forces solve F = min(M_f, mu W_f(F)) + min(M_r, mu W_r(F)) by fixed-point iteration (a
contraction with factor mu h / L); the battery scales both when c_f F_f + c_r F_r exceeds its power.
"""

from __future__ import annotations

import math


def awd_forces(si, front, rear):
    """``forces(v) -> (a [m/s^2], (F_f, F_r [N], W_f, W_r [N], T_f, T_r [N*m]))`` of the AWD vehicle ``si``
    (SI inputs) with datasheet motors ``front`` and ``rear`` (peak torque, peak power, max speed, efficiency)."""
    m = si["vehicle_mass"] + si["battery_mass"]
    m_eff = m + si.get("vehicle_rotating_mass", 0.0)
    g, th, rho = si["environment_gravity"], si["environment_grade"], si["environment_air_density"]
    A, cd, cl = si["vehicle_frontal_area"], si["vehicle_drag_coefficient"], si["vehicle_lift_coefficient"]
    rr = si["vehicle_rolling_resistance_coefficient"] * m * g
    L, h, ha = si["vehicle_wheelbase"], si["vehicle_cg_height"], si["vehicle_drag_height"]
    b = L * (1 - si["vehicle_front_weight_fraction"])
    mu, r = si["environment_road_friction_coefficient"], si["vehicle_wheel_radius"]
    # each axle's reduction gear: its own (front_motor_gear_ratio ...) or the drivetrain's
    Gf = si.get("front_motor_gear_ratio", si["drivetrain_gear_ratio"])
    Gr = si.get("rear_motor_gear_ratio", si["drivetrain_gear_ratio"])
    egf = si.get("front_motor_gear_efficiency", si.get("drivetrain_gear_efficiency", 1.0))
    egr = si.get("rear_motor_gear_efficiency", si.get("drivetrain_gear_efficiency", 1.0))
    W = m * g

    def torque(motor, w):
        if w > motor.max_speed:
            return 0.0
        return min(motor.peak_torque, motor.peak_power / w) if w > 0 else motor.peak_torque

    def forces(v):
        wf, wr = Gf * v / r, Gr * v / r
        D, LA = 0.5 * rho * v * v * cd * A, 0.5 * rho * v * v * cl * A
        Mf, Mr = egf * Gf * torque(front, wf) / r, egr * Gr * torque(rear, wr) / r
        F = 0.0
        for _ in range(200):
            Wr = (D * ha + (F - D - rr) * h - 0.5 * L * LA + W * b * math.cos(th)) / L
            Wf = W * math.cos(th) - LA - Wr
            Ff, Fr = min(Mf, mu * Wf), min(Mr, mu * Wr)
            if abs(Ff + Fr - F) < 1e-12 * max(1.0, F):
                break
            F = Ff + Fr
        demand = Ff * v / (egf * front.efficiency) + Fr * v / (egr * rear.efficiency)
        if demand > si["battery_max_power"]:
            Ff, Fr = Ff * si["battery_max_power"] / demand, Fr * si["battery_max_power"] / demand
        F = Ff + Fr
        Wr = (D * ha + (F - D - rr) * h - 0.5 * L * LA + W * b * math.cos(th)) / L
        Wf = W * math.cos(th) - LA - Wr
        return (F - W * math.sin(th) - D - rr) / m_eff, (Ff, Fr, Wf, Wr, Ff * r / (egf * Gf), Fr * r / (egr * Gr))

    return forces
