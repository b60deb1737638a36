"""The table of the steady-state equations (paper eqs. 1-16): one row per quantity, Excel and Python side by side.

Each :class:`Equation` is one row of the SteadyState sheet: its defined name
(also the key of :func:`evbook.physics.steady.steady_state`), label, symbol,
the paper's equation number, the equation as shown, the Excel formula over
defined names, the unit, and the Python function that computes the same
quantity. Each :class:`Output` is an output name of the Requirements sheet (a
contract read by CI and tools), over those names, in its reporting unit.

Read by the writer (:mod:`evbook.workbook.writer`), the formula inliner of the
study tables (:mod:`evbook.workbook.expand`) and the docs
(:func:`markdown_table`, in ``docs/architecture.md``). The Excel formulas and
the Python functions stay two independent implementations on purpose: the
test suite recomputes every formula with two spreadsheet engines and compares
them with Python to 1e-9.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

#: The words the formulas of eqs. 11, 14, 15 and 16 show where the quantity does not exist (the Python model
#: has NaN there): the same text as the string literals of the Excel formulas below.
DESCENDS_UNLIMITED = "unlimited: the trip descends (road load <= 0)"
DESCENDS_NONE = "none needed: the trip descends (road load <= 0)"
NO_BOUND = "none: the trip descends faster than rolling resistance"


def infeasible_text(bound_m: float) -> str:
    """The words of eq. 15 for a range at or beyond the eq. 14 bound ``bound_m`` [m] (as the formula's TEXT)."""
    return f"infeasible: range exceeds the {bound_m / 1000:.0f} km bound"


@dataclass(frozen=True)
class Equation:
    """One steady-state quantity: its defined name, the paper's equation, Excel formula and Python function."""

    block: str          # heading of its block on the SteadyState sheet
    name: str           # defined name = key of steady_state()
    label: str
    symbol: str
    eq: str             # the paper's equation number(s), e.g. "2", "6-7"; "" when the paper has none
    shown: str          # the equation as the sheet shows it
    formula: str        # Excel formula over defined names (with "=")
    unit: str           # SI unit of the value
    python: str         # the function that computes it in Python, relative to evbook.physics
    note: str = ""


@dataclass(frozen=True)
class Output:
    """An output name of the Requirements sheet: a formula over the SteadyState names, in its reporting unit."""

    name: str
    label: str
    eq: str
    formula: str
    unit: str


VEHICLE = 'Vehicle (paper eqs. 3, 12)'
CRUISE = 'Maximum cruise speed: rated power (paper eqs. 1, 2, 4)'
RANGE = 'Driving range at constant speed (paper eqs. 2, 3, 6-16)'
#: eq. 2, D_A = 1/2 rho V^2 C_D A, at the speed ``v`` (a defined name)
_DRAG = "=0.5*environment_air_density*{v}^2*vehicle_drag_coefficient*vehicle_frontal_area"

#: The SteadyState sheet, in sheet order.
EQUATIONS = (
    Equation(VEHICLE, 'total_mass', 'Vehicle mass with battery', 'W',
             '12', 'eq. 12: W = W0 + W_b',
             '=vehicle_mass+battery_mass',
             'kg', 'energy.total_mass'),
    Equation(VEHICLE, 'total_weight', 'Vehicle weight', 'm g',
             '', 'W = m g',
             '=total_mass*environment_gravity',
             'N', 'steady.steady_state'),
    Equation(VEHICLE, 'rolling_resistance', 'Rolling resistance', 'R_x',
             '3', 'eq. 3: R_x = f_r W',
             '=vehicle_rolling_resistance_coefficient*total_weight',
             'N', 'roadload.rolling_resistance_force',
             note='Static weight, as in the paper (eqs. 3 and 13-16)'),

    Equation(CRUISE, 'cruise_grade_force', 'Grade force at the cruise grade', 'W_x',
             '1', 'eq. 1: W_x = W sin(theta)',
             '=total_weight*SIN(environment_grade)',
             'N', 'roadload.grade_force'),
    Equation(CRUISE, 'cruise_drag_force', 'Aerodynamic drag at the cruise speed', 'D_A',
             '2', 'eq. 2: D_A = 1/2 rho V^2 C_D A',
             _DRAG.format(v="requirements_cruise_speed"),
             'N', 'roadload.aerodynamic_drag'),
    Equation(CRUISE, 'cruise_road_load', 'Road load at the cruise speed', 'D_A+R_x+W_x',
             '4', 'eq. 4 (sum of forces)',
             '=cruise_drag_force+rolling_resistance+cruise_grade_force',
             'N', 'steady.steady_state'),
    Equation(CRUISE, 'cruise_wheel_power', 'Motor power to hold the cruise speed', 'P_m',
             '4', 'eq. 4: P = (D_A+R_x+W_x) V',
             '=cruise_road_load*requirements_cruise_speed',
             'W', 'roadload.road_load_power',
             note='Rated (continuous) motor power requirement'),
    Equation(CRUISE, 'cruise_battery_draw', 'Battery power at the cruise speed', 'P_b',
             '', 'P_b = P_m / eta (Sec. II)',
             '=cruise_wheel_power/drivetrain_efficiency',
             'W', 'steady.steady_state',
             note='Rated battery power requirement'),

    Equation(RANGE, 'range_drag_force', 'Aerodynamic drag at the range speed', 'D_A',
             '2', 'eq. 2: D_A = 1/2 rho V^2 C_D A',
             _DRAG.format(v="requirements_range_speed"),
             'N', 'roadload.aerodynamic_drag'),
    Equation(RANGE, 'range_grade_force', 'Grade force of the average slope', 'W_x*',
             '6', 'eq. 6: W_x* = W sin(theta*)',
             '=total_weight*SIN(requirements_average_grade)',
             'N', 'roadload.grade_force'),
    Equation(RANGE, 'range_road_load', 'Road load over the trip', 'D_A+R_x+W_x*',
             '6', 'eq. 6 (sum of forces)',
             '=range_drag_force+rolling_resistance+range_grade_force',
             'N', 'steady.steady_state'),
    Equation(RANGE, 'trip_energy', 'Trip energy at the wheels', 'E',
             '6-7', 'eqs. 6-7: E = (D_A+R_x+W_x*) d',
             '=range_road_load*requirements_range',
             'J', 'energy.trip_energy'),
    Equation(RANGE, 'available_energy', 'Energy the battery delivers', 'E_T',
             '8', 'eq. 8: E_T = D_se W_b eta',
             '=battery_specific_energy*battery_mass*drivetrain_efficiency',
             'J', 'energy.available_energy'),
    Equation(RANGE, 'max_distance', 'Maximum distance with the candidate battery', 'd_max',
             '11', 'eq. 11: d_max = eta W_b D_se / (D_A+R_x+W_x*)',
             '=IF(range_road_load>0,drivetrain_efficiency*battery_mass*battery_specific_energy/range_road_load,'
             f'"{DESCENDS_UNLIMITED}")',
             'm', 'energy.max_distance', note='Words when the trip descends: any battery goes on for ever'),
    Equation(RANGE, 'resistance_per_mass', 'Grade and rolling resistance per unit mass', 'g(sin theta*+f_r)',
             '13', 'eq. 13 term',
             '=environment_gravity*(SIN(requirements_average_grade)+vehicle_rolling_resistance_coefficient)',
             'N/kg', 'steady.steady_state'),
    Equation(RANGE, 'range_feasible', 'Range below the eq. 14 bound?', 'd < d_bound',
             '14', 'eq. 14: d g (sin theta*+f_r) < eta D_se',
             '=requirements_range*resistance_per_mass<drivetrain_efficiency*battery_specific_energy',
             '-', 'steady.steady_state',
             note='TRUE when some battery mass reaches the range'),
    Equation(RANGE, 'distance_bound', 'Range with an infinitely heavy battery', 'd_bound',
             '14', 'eq. 14: d_bound = eta D_se / (g (sin theta*+f_r))',
             '=IF(resistance_per_mass>0,drivetrain_efficiency*battery_specific_energy/resistance_per_mass,"' + NO_BOUND + '")',
             'm', 'energy.distance_bound'),
    Equation(RANGE, 'required_battery_mass', 'Minimum battery mass for the range', 'W_b,min',
             '15', 'eq. 15: W_b >= d (D_A + g(sin theta*+f_r) W0) / (eta D_se - d g(sin theta*+f_r))',
             '=IF(range_feasible,MAX(0,requirements_range*(range_drag_force+resistance_per_mass*vehicle_mass)/(drivetrain_efficiency*battery_specific_energy-requirements_range*resistance_per_mass)),"infeasible: range exceeds the "&TEXT(distance_bound/1000,"0")&" km bound")',
             'kg', 'energy.required_battery_mass',
             note='0 when the trip descends enough that any battery reaches the range'),
    Equation(RANGE, 'required_specific_energy', 'Minimum specific energy at the candidate battery mass', 'D_se,min',
             '16', 'eq. 16: D_se >= [D_A/W_b + g(f_r+sin theta*)(1+W0/W_b)] d / eta',
             '=IF(range_road_load>0,(range_drag_force/battery_mass+resistance_per_mass*(1+vehicle_mass/battery_mass))'
             f'*requirements_range/drivetrain_efficiency,"{DESCENDS_NONE}")',
             'J/kg', 'energy.required_specific_energy', note='Words when the trip descends: no energy is needed'),
)

#: The output names (Requirements sheet), in sheet order.
OUTPUTS = (
    Output('cruise_motor_power', 'Rated motor power at the cruise speed', '4', '=cruise_wheel_power/1000', 'kW'),
    Output('cruise_battery_power', 'Rated battery power at the cruise speed', '', '=cruise_battery_draw/1000', 'kW'),
    Output('cruise_battery_current', 'Battery current at the cruise speed', '', '=cruise_battery_draw/battery_voltage', 'A'),
    Output('range_trip_energy', 'Trip energy at the wheels', '6-7', '=trip_energy/3600000', 'kWh'),
    Output('range_max_distance', 'Maximum distance with the candidate battery', '11',
           '=IF(ISNUMBER(max_distance),max_distance/1000,max_distance)', 'km'),
    Output('range_distance_bound', 'Range bound with an infinitely heavy battery', '14', '=IF(ISNUMBER(distance_bound),distance_bound/1000,distance_bound)', 'km'),
    Output('range_required_battery_mass', 'Minimum battery mass for the range', '15', '=required_battery_mass', 'kg'),
    Output('range_required_specific_energy', 'Minimum specific energy at the candidate battery mass', '16',
           '=IF(ISNUMBER(required_specific_energy),required_specific_energy/1000000,required_specific_energy)', 'MJ/kg'),
)



# --- a measured road load (vehicle.road_load: coastdown F = A + B V + C V^2 at W_test) -------------------
def drag_formula(speed: str, measured: bool = False) -> str:
    """Excel expression of the speed-dependent road load D_A [N] at ``speed`` (eq. 2; measured: B V + C V^2)."""
    if measured:
        b, c = speed_part_formulas(True)
        return f"{b}*{speed}+{c}*{speed}^2"
    return _DRAG.format(v=speed).lstrip("=")


def speed_part_formulas(measured: bool = False) -> tuple:
    """Excel expressions (B [N/(m/s)], C [N/(m/s)^2]) of :func:`drag_formula` written as B V + C V^2.

    The paper's eq. 2: B = 0, C = 1/2 rho C_D A; measured: the coastdown B and C
    (as :func:`evbook.physics.coastdown.road_load_terms`). The drive cycles
    integrate the road load in this polynomial form.
    """
    if measured:
        return "vehicle_road_load_b", "vehicle_road_load_c"
    return "0", "0.5*environment_air_density*vehicle_drag_coefficient*vehicle_frontal_area"


def rolling_formula(mass: str, measured: bool = False) -> str:
    """Excel expression of the rolling resistance R_x [N] at ``mass`` [kg] (eq. 3; measured: A W / W_test)."""
    if measured:
        return f"vehicle_road_load_a*{mass}/vehicle_road_load_test_mass"
    return f"vehicle_rolling_resistance_coefficient*{mass}*environment_gravity"


MEASURED = 'Measured road load (coastdown F = A + B V + C V^2 at W_test)'
#: The quantities a vehicle with a measured road load adds, at the top of the SteadyState sheet.
MEASURED_EQUATIONS = (
    Equation(MEASURED, 'equivalent_rolling_resistance_coefficient', 'Equivalent rolling resistance coefficient',
             'f_r', '3', 'eq. 3: f_r = A / (W_test g)',
             '=vehicle_road_load_a/(vehicle_road_load_test_mass*environment_gravity)',
             '-', 'coastdown.equivalent_rolling_resistance_coefficient',
             note='The f_r of eqs. 3 and 13-16 (the paper estimates 0.015)'),
    Equation(MEASURED, 'equivalent_drag_area', 'Equivalent drag area of the quadratic term', 'C_D A',
             '2', 'eq. 2: C_D A = 2 C / rho', '=2*vehicle_road_load_c/environment_air_density',
             'm^2', 'coastdown.equivalent_drag_area',
             note='For the reader: B V is not in it (the paper: 0.45 x 34 ft^2 = 1.42 m^2)'),
)


def equations(measured: bool = False) -> tuple:
    """The SteadyState rows: :data:`EQUATIONS`, or with a measured road load the coastdown forms.

    Measured: R_x = A W / W_test in the place of eq. 3, D_A = B V + C V^2 in the place of eq. 2,
    and f_r = A / (W_test g) in eqs. 13-16 (:mod:`evbook.physics.coastdown`).
    """
    if not measured:
        return EQUATIONS
    out = list(MEASURED_EQUATIONS)
    for e in EQUATIONS:
        if e.name == "rolling_resistance":
            e = replace(e, label="Rolling resistance (measured, at this mass)", shown="eq. 3 measured: R_x = A W / W_test",
                        formula="=" + rolling_formula("total_mass", True), python="coastdown.rolling_part",
                        note="The coastdown's constant term scales with the mass, so the battery still adds "
                             "rolling resistance (eqs. 3, 13-16)")
        elif e.name in ("cruise_drag_force", "range_drag_force"):
            v = "requirements_cruise_speed" if e.name.startswith("cruise") else "requirements_range_speed"
            e = replace(e, label=e.label.replace("Aerodynamic drag", "Speed-dependent road load (measured)"),
                        shown="eq. 2 measured: D_A = B V + C V^2", formula="=" + drag_formula(v, True),
                        python="coastdown.speed_part")
        elif e.name == "resistance_per_mass":
            e = replace(e, formula=e.formula.replace("vehicle_rolling_resistance_coefficient",
                                                     "equivalent_rolling_resistance_coefficient"))
        out.append(e)
    return tuple(out)


#: {output name: formula} (as written on the Requirements sheet).
REQUIREMENT_FORMULAS = {o.name: o.formula for o in OUTPUTS}

BY_NAME = {e.name: e for e in EQUATIONS}


#: What the sheets say where the range model would be, in a dynamics-only study.
NO_RANGE_WORDS = ("Not computed: no range inputs (battery.specific_energy, requirements.range, "
                  "requirements.range_speed and requirements.average_grade are not given: a dynamics-only study). "
                  "Add all four to the input file for the range model (eqs. 6-16).")


def blocks(measured: bool = False) -> list:
    """[(block heading, [Equation, ...])] in sheet order (``measured``: a vehicle.road_load vehicle)."""
    out: list = []
    for e in equations(measured):
        if not out or out[-1][0] != e.block:
            out.append((e.block, []))
        out[-1][1].append(e)
    return out


def definitions(measured: bool = False) -> dict:
    """{name: formula without '='} of every steady-state quantity and output name."""
    out = {e.name: e.formula.lstrip("=") for e in equations(measured)}
    out.update({o.name: o.formula.lstrip("=") for o in OUTPUTS})
    return out


def markdown_table() -> str:
    """The table as Markdown (``docs/architecture.md`` carries it; a test keeps the two equal)."""
    lines = ["| name | paper eq. | symbol | unit | Excel formula | Python |", "| --- | --- | --- | --- | --- | --- |"]
    for e in EQUATIONS:
        formula = e.formula.replace("|", "\\|")
        lines.append(f"| `{e.name}` | {e.eq or '-'} | {e.symbol} | {e.unit} | `{formula}` | `{e.python}` |")
    for o in OUTPUTS:
        lines.append(f"| `{o.name}` (output) | {o.eq or '-'} | | {o.unit} | `{o.formula}` | `steady.steady_state` |")
    return "\n".join(lines) + "\n"


#: {name: words} the formula shows where the Python value is NaN (the infeasible eq. 15 mass: :func:`infeasible_text`).
_MISSING = {
    "max_distance": DESCENDS_UNLIMITED, "range_max_distance": DESCENDS_UNLIMITED,                 # eq. 11
    "distance_bound": NO_BOUND, "range_distance_bound": NO_BOUND,                                 # eq. 14
    "required_specific_energy": DESCENDS_NONE, "range_required_specific_energy": DESCENDS_NONE,   # eq. 16
}


def missing_words(name: str, results: dict) -> str | None:
    """Why the quantity ``name`` has no value, in the words its formula shows; None if it has one.

    Parameters
    ----------
    name : str
        A name of the equation table (:data:`EQUATIONS`, :data:`OUTPUTS`).
    results : dict
        :func:`evbook.physics.steady.steady_state` of the inputs (NaN where a quantity does not exist;
        the eq. 15 words cite its ``distance_bound`` [m]).
    """
    value = results[name]
    if isinstance(value, bool) or not math.isnan(value):
        return None
    if name in ("required_battery_mass", "range_required_battery_mass"):                       # eq. 15
        bound = results["distance_bound"]
        return infeasible_text(math.inf if math.isnan(bound) else bound)
    return _MISSING.get(name)
