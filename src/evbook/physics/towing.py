"""Towing: the paper's steady-state model with a trailer (eqs. 1-4 and 11 with the trailer's mass and area).

Beyond the paper. The trailer adds its mass to the rolling resistance (eq. 3, at the vehicle's f_r) and to the
grade force (eq. 1), and its frontal area increment dA to the drag (eq. 2, at the vehicle's C_D: the quadratic
term scales by (A + dA) / A, for the paper's terms and for a measured coastdown alike). The Requirements
sheet writes the same quantities as live formulas (:mod:`evbook.workbook.sheets.towing`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .coastdown import road_load_terms, steady_road_load
from .energy import total_mass


@dataclass(frozen=True)
class Towing:
    """One vehicle towing (SI).

    Attributes
    ----------
    mass : float
        Vehicle, battery and trailer, W + W_t [kg].
    road_load : float
        At the towing speed on the towing grade, eqs. 1-3 with the trailer [N].
    motor_power, battery_power : float
        P = F V (eq. 4) [W] and P / eta (Sec. II) [W].
    trip_road_load : float
        At the towing speed on the trip's average grade (``requirements_average_grade``; nan without the range
        inputs) [N].
    range : float
        d = eta W_b D_se / F (eq. 11 with the trailer's road load) [m]; nan without the range inputs, inf where the
        trip's road load is not positive.
    """

    mass: float
    road_load: float
    motor_power: float
    battery_power: float
    trip_road_load: float
    range: float


def road_load_with_trailer(si, speed, grade) -> float:
    """F = D_A + R_x + W_x at W + W_t (eqs. 1-3, :func:`evbook.physics.coastdown.steady_road_load`) + c (dA / A)
    V^2, the trailer's share of the quadratic term (c of :func:`evbook.physics.coastdown.road_load_terms`) [N].

    ``si`` holds ``requirements_towing_trailer_mass`` [kg] and ``requirements_towing_frontal_area_increment``
    [m^2] with the vehicle's inputs.
    """
    _, _, c = road_load_terms(si)
    m = total_mass(si["vehicle_mass"], si["battery_mass"]) + si["requirements_towing_trailer_mass"]
    extra = c * si["requirements_towing_frontal_area_increment"] / si["vehicle_frontal_area"] * speed ** 2
    return float(steady_road_load(si, speed, m, grade)) + extra


def towing(si) -> Towing:
    """The towing demands of ``si`` (``requirements_towing_*``: trailer mass, area increment, speed, grade)."""
    v = si["requirements_towing_speed"]
    force = road_load_with_trailer(si, v, si["requirements_towing_grade"])
    power = force * v                                                                     # eq. 4
    eta = si["drivetrain_efficiency"]
    trip = math.nan
    distance = math.nan
    if si.get("battery_specific_energy") is not None and si.get("requirements_average_grade") is not None:
        trip = road_load_with_trailer(si, v, si["requirements_average_grade"])
        energy = si["battery_mass"] * si["battery_specific_energy"]
        distance = eta * energy / trip if trip > 0 else math.inf                          # eq. 11
    return Towing(total_mass(si["vehicle_mass"], si["battery_mass"]) + si["requirements_towing_trailer_mass"],
                  force, power, power / eta, trip, distance)
