"""Write the requirements workbook.

The steady-state model (paper eqs. 1-16) is written as live formulas over
named input cells, each formula carrying the value :mod:`evbook.physics.steady`
computed in Python as its cached result. The writer does no physics: every
number it writes comes from the model; every formula it writes is the same
equation over defined names, so that an independent engine recomputing the
formulas must reproduce the model.

Sheets: Key, Inputs, SteadyState, Requirements, Sweeps, Checks (and the
dynamic sheets, where the input has a motor).
"""

from __future__ import annotations

import io
import math

import xlsxwriter
from xlsxwriter.utility import xl_rowcol_to_cell

from ..io.units import KG_PER_LB, MPS_PER_MPH, M_PER_MI, W_PER_HP
from ..io.inputs import Field, InputItem, Inputs, describe_bounds
from ..model.cycles import compute as compute_cycles
from ..model.dynamic import TRACE_DT
from ..model import equations
from ..model.equations import REQUIREMENT_FORMULAS, drag_formula, rolling_formula
from ..physics import coastdown, steady
from ..version import __version__
from . import numformat
from .book import COLOURS, Book, row_height
from .build_record import write_record
from .cell_values import NOT_AVAILABLE, shown_results, status_text
from .layout import CHECKS, INPUTS, KEY, NAMES, letter
from .layout import (SHEET_CALC, SHEET_CHECKS, SHEET_CYCLES, SHEET_DYN, SHEET_INPUTS, SHEET_KEY, SHEET_NAMES,
                     SHEET_REQ, SHEET_SENS, SHEET_STUDIES, SHEET_SUMMARY, SHEET_SWEEPS, SHEET_TRACE)
from .sheets.acceleration import write_acceleration
from .sheets.cycles import write_cycles
from .sheets.derived import write_derived
from .sheets.dynamic import write_dynamic, write_motor_inputs
from .sheets.studies import write_definitions, write_sensitivity, write_studies
from .sheets.summary import write_summary
from .stale_marks import REBUILD_FILL, STALE_FILL, STALE_FONT
from .formula_meaning import constant

# ---------------------------------------------------------------------------
def _si_formula(cell: str, item: InputItem) -> str:
    """The SI value of an input cell as a formula of that cell."""
    f = item.field
    if f.dimension == "choice" or not item.unit:
        return f"={cell}"
    if item.slope:
        return f"=ATAN({cell}*{constant(item.factor, 15)})"
    if item.factor == 1.0:
        return f"={cell}*1"
    return f"={cell}*{constant(item.factor, 15)}"


def _validity_formula(name: str, f: Field, unit_cell: str | None = None, unit: str = "") -> str:
    """A TRUE/FALSE formula: the named SI value is within the field's bounds.

    With ``unit_cell``, the unit cell must also still read ``unit``: the SI
    formula's conversion factor was fixed at build time, so an edited unit
    needs a rebuild (``evbook build --from``).
    """
    if f.dimension == "choice":
        opts = ",".join(f'{name}="{c}"' for c in f.choices)
        return f"=OR({opts})"
    if unit_cell is not None:
        inner = _validity_formula(name, f)[1:]
        quoted = unit.replace('"', '""')
        return f'=AND({unit_cell}="{quoted}",{inner})'
    
    conds = []
    if f.lower is not None:
        conds.append(f"{name}{'>' if f.lower_open else '>='}{constant(f.lower, 15)}")
    if f.upper is not None:
        conds.append(f"{name}{'<' if f.upper_open else '<='}{constant(f.upper, 15)}")
    if f.dimension == "count":
        conds.append(f"{name}=INT({name})")
    test = "TRUE" if not conds else conds[0] if len(conds) == 1 else f"AND({','.join(conds)})"
    return f"=IF(ISNUMBER({name}),{test},FALSE)"


def _validity_value(item: InputItem) -> bool:
    f, v = item.field, item.si
    if f.dimension == "choice":
        return v in f.choices
    ok = True
    if f.lower is not None:
        ok &= v > f.lower if f.lower_open else v >= f.lower
    if f.upper is not None:
        ok &= v < f.upper if f.upper_open else v <= f.upper
    return bool(ok)


def _user_bounds_formula(cell: str, item: InputItem) -> str | None:
    """Data-validation formula over the user's cell (bounds in the user's unit)."""
    f = item.field
    if f.dimension == "choice":
        return None
    conds = [f"ISNUMBER({cell})"]
    if item.slope:
        return f"=ISNUMBER({cell})"
    factor = item.factor if item.unit else 1.0
    for bound, is_open, op_open, op_closed in ((f.lower, f.lower_open, ">", ">="),
                                               (f.upper, f.upper_open, "<", "<=")):
        if bound is not None:
            conds.append(f"{cell}{op_open if is_open else op_closed}{constant(bound / factor, 15)}")
    if f.dimension == "count":
        conds.append(f"{cell}=INT({cell})")
    return f"=AND({','.join(conds)})"


class Writer:
    """Lays out the sheets of one workbook from the inputs and model results."""

    def __init__(self, book: Book, inputs: Inputs, results: dict, dynamic=None, derived=None, studies=None,
                 acceleration=None, cycles=None):
        self.b = book
        self.acceleration = acceleration
        self.cycles = cycles
        self.inputs = inputs
        self.si = inputs.si
        self.model = results              # the steady-state model's numbers (NaN, bool)
        self.r = shown_results(results)   # what the formula cells show: words for NaN, PASS/FAIL for verdicts
        self.shown: dict = {}             # other model values turned into what the cells show
        self.dynamic = dynamic
        self.derived = derived
        self.studies = studies
        self.checks_value = True
        #: the road load is the measured coastdown fit vehicle.road_load (formulas over A, B, C, W_test)
        self.measured_road_load = coastdown.uses_measured_road_load(self.si)
        wb = book.wb
        # sheet order: the key first, then by role
        self.ws_summary = book.add_sheet(SHEET_SUMMARY)
        self.summary_charts: dict = {}    # "fig3"/"fig8"/"fig9" -> a function making that chart for the Summary
        self.ws_key = book.add_sheet(SHEET_KEY)
        self.ws_inputs = book.add_sheet(SHEET_INPUTS)
        self.ws_calc = book.add_sheet(SHEET_CALC)
        self.ws_req = book.add_sheet(SHEET_REQ)
        self.ws_sweeps = book.add_sheet(SHEET_SWEEPS)
        self.ws_checks = book.add_sheet(SHEET_CHECKS)
        self.input_cells: dict = {}       # name -> (row, col) of the user's value cell
        self.extra_sheets, self.extra_titles = [], {}
        if dynamic is not None:
            self.ws_dyn = book.add_sheet(SHEET_DYN)
            self.ws_trace = book.add_sheet(SHEET_TRACE)
            self.extra_sheets = [
                (SHEET_DYN, "0-60 mph run (Python, eqs. 17-23): summary, requirement, the inputs it was "
                               "computed with and the staleness flag, the Fig. 9 battery-mass sweep"),
                (SHEET_TRACE, f"Time trace of the 0-60 mph run every {TRACE_DT} s, with the Fig. 8 chart"),
            ]
            self.extra_titles = {self.ws_dyn: "Dynamic model: full-throttle 0-60 mph (paper Section III, "
                                              "eqs. 17-23), computed in Python",
                                 self.ws_trace: "Trace of the 0-60 mph run (Python-computed)"}
        if cycles is not None:
            self.ws_cycles = book.add_sheet(SHEET_CYCLES)
            self.extra_sheets.append((SHEET_CYCLES, "Drive cycles (UDDS, HWFET, US06, WLTC, CSV): energy, "
                                                    "consumption, range, peak power, RMS torque as live formulas over "
                                                    "the traces; trace following (Python); combined figure; charts"))
            self.extra_titles[self.ws_cycles] = ("Drive cycles: eqs. 4/17 integrated over speed traces (live), "
                                                 "trace following (Python)")
        if studies is not None and inputs.studies.sweeps:
            self.ws_studies = book.add_sheet(SHEET_STUDIES)
            self.extra_sheets.append((SHEET_STUDIES, "Trade-off sweeps of studies.sweeps: 1-D tables with charts, "
                                                     "2-D tables with a colour scale and the requirement's contour"))
            self.extra_titles[self.ws_studies] = "Trade-off studies (studies.sweeps)"
        if studies is not None and inputs.studies.sensitivity:
            self.ws_sens = book.add_sheet(SHEET_SENS)
            self.extra_sheets.append((SHEET_SENS, "Sensitivity of key outputs to -/+ a step of each input, "
                                                  "sorted, with tornado charts"))
            self.extra_titles[self.ws_sens] = "Sensitivity (studies.sensitivity)"

    # ------------------------------------------------------------------ inputs
    def write_inputs(self):
        b, ws = self.b, self.ws_inputs
        ws.set_column("A:A", 52)
        ws.set_column("B:B", 10)
        ws.set_column("C:C", 12)
        ws.set_column("D:D", 11)
        ws.set_column("E:E", 16)
        ws.set_column("F:F", 9)
        ws.set_column("G:G", 40)
        ws.set_column("H:H", 46)
        ws.write_string(3, 0, "Edit the yellow cells (column C, in the unit of column D). Column E converts to SI; "
                        "its defined name is the YAML path joined by underscores.", b.f_name)
        headers = ["Quantity", "Symbol", "Value (as given)", "Unit (as given)", "SI value", "SI unit",
                   "Defined name of the SI cell (YAML key, _ for .)", "Source in the paper"]
        row = INPUTS.header_row
        for col, h in enumerate(headers):
            ws.write_string(row, col, h, b.f_header)
        ws.freeze_panes(row + 1, 0)
        row += 1
        section = None
        for item in self.inputs.all_items():
            f = item.field
            sec = f.path[0] if f.path[0] != "studies" else f"studies.{f.path[1]}"
            if sec != section:
                section = sec
                ws.write_string(row, 0, sec, b.f_subtitle)
                row += 1
            self._input_row(row, item)
            row += 1
        if self.inputs.motor is not None:
            row = write_motor_inputs(self, row)
        if self.inputs.studies is not None:
            row = write_definitions(self, row)
        self.inputs_end_row = row

    def _input_row(self, row: int, item: InputItem):
        b, ws, c = self.b, self.ws_inputs, INPUTS
        f = item.field
        ws.write_string(row, c.quantity, f.label, b.f_text)
        ws.write_string(row, c.symbol, f.symbol, b.f_text)
        cell = xl_rowcol_to_cell(row, c.value)
        if f.dimension == "choice":
            ws.write_string(row, c.value, item.value, b.f_input_text)
            ws.data_validation(row, c.value, row, c.value, {
                "validate": "list", "source": list(f.choices),
                "error_title": "Invalid input", "error_message": f"{f.key} must be one of {', '.join(f.choices)}"})
        else:
            ws.write_number(row, c.value, item.value, b.f_input)
            vf = _user_bounds_formula(cell, item)
            ws.data_validation(row, c.value, row, c.value, {
                "validate": "custom", "value": vf, "ignore_blank": False,
                "error_title": "Invalid input",
                "error_message": f"{f.key} {describe_bounds(f)} (in {item.unit or 'plain numbers'})"[:255]})
        ws.write_comment(row, c.value, f"{f.key}: {f.description}", {"x_scale": 2, "y_scale": 1})
        ws.write_string(row, c.unit, item.unit, b.f_text)
        b.formula(ws, row, c.si, _si_formula(cell, item), item.si, b.f_formula_gen, guard=None)  # =C7*0.45359237
        ws.write_string(row, c.si_unit, item.si_unit, b.f_text)
        ws.write_string(row, c.key, item.name, b.f_name)
        ws.write_string(row, c.source, f.source, b.f_text)
        b.define(item.name, SHEET_INPUTS, row, c.si, unit=item.si_unit)
        self.input_cells[item.name] = (row, c.value)

    # ----------------------------------------------------------- steady state
    def write_steady_state(self):
        b, ws, r = self.b, self.ws_calc, self.r
        ws.set_column("A:A", 50)
        ws.set_column("B:B", 10)
        ws.set_column("C:C", 34)
        ws.set_column("D:D", 18)
        ws.set_column("E:E", 8)
        ws.set_column("F:F", 28)
        ws.set_column("G:G", 60)
        headers = ["Quantity", "Symbol", "Equation", "Value", "Unit", "Defined name", "Note"]
        row = 3
        for col, h in enumerate(headers):
            ws.write_string(row, col, h, b.f_header)
        ws.freeze_panes(row + 1, 0)
        row += 1
        for block, items in equations.blocks(self.measured_road_load):
            ws.write_string(row, 0, block, b.f_subtitle)
            row += 1
            if not self.inputs.has_range and all(e.name in steady.RANGE_RESULTS for e in items):
                ws.write_string(row, 0, equations.NO_RANGE_WORDS, b.f_name)    # a dynamics-only study
                row += 2
                continue
            for e in items:
                ws.write_string(row, 0, e.label, b.f_text)
                ws.write_string(row, 1, e.symbol, b.f_text)
                ws.write_string(row, 2, e.shown, b.f_text)
                value = r[e.name]
                fmt = b.f_formula_gen if isinstance(value, (bool, str)) else b.f_formula
                b.formula(ws, row, 3, e.formula, value, fmt)
                ws.write_string(row, 4, e.unit, b.f_text)
                ws.write_string(row, 5, e.name, b.f_name)
                if e.note:
                    ws.write_string(row, 6, e.note, b.f_text)
                b.define(e.name, SHEET_CALC, row, 3, unit=e.unit)
                row += 1
            row += 1

    # ------------------------------------------------------------ requirements
    def write_requirements(self):
        b, ws, r = self.b, self.ws_req, self.r
        ws.set_column("A:A", 34)
        ws.set_column("B:B", 14)
        ws.set_column("C:C", 8)
        ws.set_column("D:D", 72)
        ws.set_column("E:E", 14)
        ws.set_column("F:F", 8)
        ws.set_column("G:G", 13)
        ws.set_column("H:H", 8)
        ws.set_column("I:I", 14)
        ws.set_column("J:J", 14)
        ws.set_column("K:K", 9)
        ws.set_column("L:L", 30)
        headers = ["Vehicle requirement", "Target", "Unit", "Component requirement (defined name)", "Required",
                   "Unit", "US units", "Unit", "Candidate (unit of Required)", "Margin (unit of Required)", "Status",
                   "Candidate is"]
        row = 3
        for col, h in enumerate(headers):
            ws.write_string(row, col, h, b.f_header)
        ws.freeze_panes(row + 1, 0)
        row += 1
        kw_hp = f"/{constant(W_PER_HP / 1000, 15)}"
        cruise_target = self.typed_target("requirements_cruise_speed")     # in the unit typed (issue 9)
        range_target = self.typed_target("requirements_range") if self.inputs.has_range else None
        rows = [
            ("Maximum cruise speed", cruise_target, "cruise_motor_power", "Rated motor power (eq. 4)",
             REQUIREMENT_FORMULAS["cruise_motor_power"], "kW", (kw_hp, "hp"), None, None, None, "no motor rating given"),
            ("Maximum cruise speed", cruise_target, "cruise_battery_power", "Rated battery power (P_m / eta)",
             REQUIREMENT_FORMULAS["cruise_battery_power"], "kW", (kw_hp, "hp"),
             ("=battery_max_power/1000", "cand_battery_power"),
             ("margin_battery_power", "=req_cand_battery_power-cruise_battery_power"),
             ("status_battery_power", '=IF(req_margin_battery_power>=0,"PASS","FAIL")'),
             "battery.max_power"),
            ("Maximum cruise speed", cruise_target, "cruise_battery_current",
             "Battery current at the pack voltage (P_b / U)", REQUIREMENT_FORMULAS["cruise_battery_current"], "A", None,
             ("=battery_max_power/battery_voltage", "cand_battery_current"),
             ("margin_battery_current", "=req_cand_battery_current-cruise_battery_current"),
             ("status_battery_current", '=IF(req_margin_battery_current>=0,"PASS","FAIL")'),
             "battery.max_power / battery.voltage"),
            ("Driving range", range_target, "range_trip_energy", "Trip energy at the wheels (eqs. 6-7)",
             REQUIREMENT_FORMULAS["range_trip_energy"], "kWh", None,
             ("=available_energy/3600000", "cand_energy"),
             ("margin_energy", "=req_cand_energy-range_trip_energy"),
             ("status_energy", '=IF(req_margin_energy>=0,"PASS","FAIL")'),
             "energy delivered, eq. 8"),
            ("Driving range", range_target, "range_max_distance", "Maximum distance with the battery (eq. 11)",
             REQUIREMENT_FORMULAS["range_max_distance"], "km", (f"/{constant(M_PER_MI / 1000, 15)}", "mi"),
             ("=requirements_range/1000", "target_range_km"),
             ("margin_max_distance", '=IF(ISNUMBER(range_max_distance),range_max_distance-req_target_range_km,"n/a")'),
             ("status_max_distance", '=IF(ISNUMBER(req_margin_max_distance),IF(req_margin_max_distance>=0,"PASS","FAIL"),'
              'IF(N(range_road_load)<=0,"PASS","FAIL"))'),
             "the required range"),
            ("Driving range", range_target, "range_distance_bound", "Range bound, infinite battery (eq. 14)",
             REQUIREMENT_FORMULAS["range_distance_bound"], "km",
             (f"/{constant(M_PER_MI / 1000, 15)}", "mi"),
             ("=requirements_range/1000", None),
             ("margin_distance_bound", '=IF(ISNUMBER(range_distance_bound),range_distance_bound'
                                       '-requirements_range/1000,"n/a")'),
             ("status_distance_bound", '=IF(range_feasible,"PASS","FAIL")'),
             "the required range"),
            ("Driving range", range_target, "range_required_battery_mass",
             "Minimum battery mass at the specific energy (eq. 15)", REQUIREMENT_FORMULAS["range_required_battery_mass"], "kg",
             (f"/{constant(KG_PER_LB, 15)}", "lb"),
             ("=battery_mass", "cand_battery_mass"),
             ("margin_battery_mass", '=IF(range_feasible,battery_mass-range_required_battery_mass,"n/a")'),
             ("status_battery_mass", '=IF(ISNUMBER(max_distance),IF(max_distance>=requirements_range,"PASS","FAIL"),'
              'IF(N(range_road_load)<=0,"PASS","FAIL"))'),
             "battery.mass"),
            ("Driving range", range_target, "range_required_specific_energy",
             "Minimum specific energy at the battery mass (eq. 16)",
             REQUIREMENT_FORMULAS["range_required_specific_energy"],
             "MJ/kg", (f"*{constant(1e6 / 3600, 15)}", "Wh/kg"),
             ("=battery_specific_energy/1000000", "cand_specific_energy"),
             ("margin_specific_energy", '=IF(ISNUMBER(range_required_specific_energy),req_cand_specific_energy'
                                        '-range_required_specific_energy,"n/a")'),
             ("status_specific_energy", '=IF(ISNUMBER(req_margin_specific_energy),IF(req_margin_specific_energy>=0,"PASS",'
              '"FAIL"),IF(N(range_road_load)<=0,"PASS","FAIL"))'),
             "battery.specific_energy"),
        ]
        if not self.inputs.has_range:          # a dynamics-only study: the range rows say why below
            rows = [x for x in rows if x[2] not in steady.RANGE_RESULTS]
        if self.dynamic is not None:
            rows += self._dynamic_requirement_rows(kw_hp)
        r = {**r, **self.shown}
        self.req_rows = {}
        for (req, target, name, label, formula, unit, us, cand, margin, status, cand_note) in rows:
            ws.write_string(row, 0, req, b.f_text)
            self.write_target(ws, row, 1, target)
            ws.write_string(row, 3, f"{label}  [{name}]", b.f_text)
            value = r[name]
            fmt = b.f_output if isinstance(value, float) else b.f_formula_gen
            b.formula(ws, row, 4, formula, value, fmt)
            b.define(name, SHEET_REQ, row, 4, unit=unit)
            ws.write_string(row, 5, unit, b.f_text)
            if us is not None:
                conv, us_unit = us
                if isinstance(value, float):
                    us_val = value / _conv_value(conv)
                else:
                    us_val = "n/a"
                if name in ("range_distance_bound", "range_required_battery_mass", "range_max_distance",
                            "range_required_specific_energy"):   # may hold words
                    us_formula = f'=IF(ISNUMBER({name}),{name}{conv},"n/a")'
                else:
                    us_formula = f"={name}{conv}"
                b.formula(ws, row, 6, us_formula, us_val,
                          b.f_output if isinstance(us_val, float) else b.f_formula_gen)
                ws.write_string(row, 7, us_unit, b.f_text)
            if cand is not None:
                cformula, cname = cand
                cvalue = r[cname] if cname else self.si["requirements_range"] / 1000
                b.formula(ws, row, 8, cformula, cvalue, b.f_formula)
                if cname:
                    b.define(f"req_{cname}", SHEET_REQ, row, 8, unit=unit)
            if margin is not None:
                mname, mformula = margin
                b.formula(ws, row, 9, mformula, r[mname], b.f_formula if isinstance(r[mname], float)
                          else b.f_formula_gen)
                b.define(f"req_{mname}", SHEET_REQ, row, 9, unit=unit)
            if status is not None:
                sname, sformula = status
                b.formula(ws, row, 10, sformula, r[sname], b.f_check)
                b.define(f"req_{sname}", SHEET_REQ, row, 10, unit="PASS/FAIL")
                b.colour_status(ws, row, 10)
            ws.write_string(row, 11, cand_note, b.f_name)
            self.req_rows[name] = row
            row += 1
        row += 1
        if not self.inputs.has_range:
            ws.write_string(row, 0, f"Driving range: {equations.NO_RANGE_WORDS}", b.f_name)
            row += 1
        ws.write_string(row, 0, "The maximum cruise speed sets the rated (continuous) motor and battery power; "
                        "the 0-60 mph time sets the peak power (Dynamic sheet).", b.f_name)
        row += 1
        if self.derived is not None:
            row = write_derived(self, row)
        if self.acceleration is not None:
            row = write_acceleration(self, row)
        self.req_end_row = row + 1

    def _dynamic_requirement_rows(self, kw_hp):
        """0-60 mph rows of the Requirements sheet: over the Python-computed results."""
        dyn, si = self.dynamic, self.si
        target = self.typed_target("requirements_zero_to_sixty")
        values = dyn.requirement_values(si)
        values["margin_time"] = _shown(values["margin_time"])
        values["status_time"] = status_text(values["status_time"])
        self.shown.update(values)
        req = "0-60 mph time"
        return [
            (req, target, "req_zero_to_sixty_time", "Simulated 0-60 mph time (eqs. 17-23, Python)",
             "=zero_to_sixty_time", "s", None, ("=requirements_zero_to_sixty", "cand_time"),
             ("margin_time", "=zero_to_sixty_margin"), ("status_time", "=zero_to_sixty_status"),
             "requirements.zero_to_sixty"),
            (req, target, "req_peak_motor_power", "Peak motor power in the run", "=peak_motor_power", "kW",
             (kw_hp, "hp"), None, None, None, "the motor curve gives it"),
            (req, target, "req_peak_motor_torque", "Peak motor torque in the run", "=peak_motor_torque", "N*m",
             None, None, None, None, "the motor curve gives it"),
            (req, target, "req_peak_battery_power", "Peak battery power in the run", "=peak_battery_power", "kW",
             (kw_hp, "hp"), ("=battery_max_power/1000", "cand_peak_battery_power"), None, None,
             "battery.max_power: the run never exceeds it (it caps the motor torque)"),
            (req, target, "req_peak_battery_current", "Peak battery current at the pack voltage",
             "=peak_battery_current", "A", None,
             ("=battery_max_power/battery_voltage", "cand_peak_battery_current"), None, None,
             "battery.max_power / battery.voltage"),
        ]

    def typed_target(self, name: str) -> tuple:
        """(formula, value, unit) of a requirement in the unit the user typed (numformat.typed_expression)."""
        expr, value, unit = numformat.typed_expression(name, self.inputs.items[name])
        return "=" + expr, value, unit

    def write_target(self, ws, row, col, target):
        """A target value (col) and its unit (col + 1), with the decimals the user typed."""
        formula, value, unit = target
        fmt = self.b.variant(self.b.f_formula, num_format=numformat.excel_format(numformat.exact_decimals(value)))
        self.b.formula(ws, row, col, formula, value, fmt)
        ws.axis_cells.add((row, col))
        ws.write_string(row, col + 1, unit, self.b.f_text)

    # ------------------------------------------------------------------ sweeps
    def write_sweeps(self):
        ws = self.ws_sweeps
        ws.set_column("A:A", 12)
        ws.set_column("B:L", 14)
        row = 3
        if self.inputs.has_range:
            end = self._fig2(row)
        else:                                  # a dynamics-only study: Fig. 2 is the range model
            self.ws_sweeps.write_string(row, 0, "Figure 2: minimum battery mass vs specific energy (eq. 16)",
                                        self.b.f_subtitle)
            self.ws_sweeps.write_string(row + 1, 0, equations.NO_RANGE_WORDS, self.b.f_name)
            end = row + 1
        ws.keep_together.append((row, end))
        row = end + 2
        end = self._fig3(row)
        ws.keep_together.append((row, end))
        row = end + 2
        end = self._fig4(row)
        ws.keep_together.append((row, end))

    def _sweep_header(self, row, title, note, headers):
        b, ws = self.b, self.ws_sweeps
        ws.write_string(row, 0, title, b.f_subtitle)
        ws.write_string(row + 1, 0, note, b.f_name)
        for col, h in enumerate(headers):
            ws.write_string(row + 2, col, h, b.f_header)
        ws.set_row(row + 2, 45)
        return row + 3

    def _fig2(self, row):
        b, ws = self.b, self.ws_sweeps
        ranges = list(self.inputs.fig2_ranges)
        req_item = self.inputs.items["requirements_range"]
        curves = ranges + [req_item]
        sw = steady.fig2_sweep(self.si, [it.si for it in curves])
        mass_item = self.inputs.items["studies_fig2_battery_mass_min"]
        headers = ["Grid position [-]", "Battery mass W_b [kg]", f"Battery mass [{mass_item.unit or 'kg'}]"]
        headers += [f"Curve {k}: specific energy needed [MJ/kg]" for k in range(1, len(ranges) + 1)]
        headers += ["Required range: specific energy needed [MJ/kg]"]
        row = self._sweep_header(
            row, "Figure 2: minimum battery mass vs specific energy, for several driving ranges (eq. 16)",
            "At requirements.range_speed and requirements.average_grade. Each curve is the specific energy needed "
            "(eq. 16) at each battery mass: the same curve as the minimum battery mass at each specific energy "
            "(eq. 15), without the eq. 14 asymptote. The candidate battery must lie above the required range's "
            "curve.", headers)
        # series names: live text from the ranges, in the unit typed
        names_row = row
        ws.write_string(names_row, 2, "Curve name:", b.f_name)
        for k, it in enumerate(curves):
            expr, value, unit = numformat.typed_expression(it.name, it)
            d = numformat.exact_decimals(value)
            text = numformat.format_value(value, unit, d)
            prefix = "Required: d = " if it is req_item else "d = "
            b.formula(ws, names_row, 3 + k, f'="{prefix}"&TEXT({expr},"{numformat.text_format(d)}")&" {unit}"',
                      prefix + text, b.f_formula_gen)
        row += 1
        first = row
        lb = sw["battery_mass"] / (mass_item.factor if mass_item.unit else 1.0)
        lb_fmt = b.axis(b.f_formula, lb)
        for i, s in enumerate(sw["position"]):
            ws.write_number(row, 0, float(s), b.f_layout)
            pos = xl_rowcol_to_cell(row, 0, col_abs=True)
            mass_cell = xl_rowcol_to_cell(row, 1, col_abs=True)
            b.formula(ws, row, 1, f"=studies_fig2_battery_mass_min+(studies_fig2_battery_mass_max"
                      f"-studies_fig2_battery_mass_min)*{pos}", sw["battery_mass"][i], b.f_formula)
            factor = mass_item.factor if mass_item.unit else 1.0
            b.formula(ws, row, 2, f"={mass_cell}/{constant(factor, 15)}", float(lb[i]), lb_fmt)
            ws.axis_cells.add((row, 2))
            for k, it in enumerate(curves):
                b.formula(ws, row, 3 + k,
                          f"=(range_drag_force/{mass_cell}+resistance_per_mass*(1+vehicle_mass/{mass_cell}))"
                          f"*{it.name}/drivetrain_efficiency/1000000", sw["specific_energy"][k][i], b.f_formula)
            row += 1
        last = row - 1
        # the candidate battery, a point on the chart
        ws.write_string(row, 2, "Candidate:", b.f_name)
        b.formula(ws, row, 3, "=battery_specific_energy/1000000", self.si["battery_specific_energy"] / 1e6,
                  b.f_formula)
        ws.write_string(row, 4, "MJ/kg", b.f_text)
        b.formula(ws, row, 5, "=battery_mass", self.si["battery_mass"], b.f_formula)
        ws.write_string(row, 6, "kg", b.f_text)
        cand_row = row
        row += 1

        def make(size=(620, 380)):
            chart = b.wb.add_chart({"type": "scatter", "subtype": "straight"})
            for k, it in enumerate(curves):
                col = 3 + k
                opts = {"name": [SHEET_SWEEPS, names_row, col], "categories": [SHEET_SWEEPS, first, col, last, col],
                        "values": [SHEET_SWEEPS, first, 1, last, 1]}
                if it is req_item:
                    opts["line"] = {"color": "#C00000", "width": 2.25, "dash_type": "dash"}
                chart.add_series(opts)
            chart.add_series({"name": "Candidate battery", "categories": [SHEET_SWEEPS, cand_row, 3, cand_row, 3],
                              "values": [SHEET_SWEEPS, cand_row, 5, cand_row, 5],
                              "marker": {"type": "diamond", "size": 9, "fill": {"color": "#000000"}},
                              "line": {"none": True}})
            chart.set_title({"name": "Fig. 2: Minimum battery mass vs specific energy"})
            chart.set_x_axis({"name": "Battery specific energy D_se [MJ/kg]", "min": 0})
            chart.set_y_axis({"name": "Minimum battery mass W_b [kg]"})
            chart.set_legend({"position": "bottom"})
            chart.set_size({"width": size[0], "height": size[1]})
            return chart

        ws.insert_chart(first, 5 + len(curves), make())
        return max(row, first + 20)

    def _fig3(self, row):
        b, ws = self.b, self.ws_sweeps
        sw = steady.fig3_sweep(self.si)
        cruise = self.inputs.items["requirements_cruise_speed"]
        # the speed column in the unit the user typed the cruise speed in
        x_col = {"km/h": 2, "kph": 2, "mph": 3, "mi/h": 3}.get(cruise.unit, 1 if cruise.unit in ("m/s",) else 3)
        x_unit = {1: "m/s", 2: "km/h", 3: "mph"}[x_col]
        row = self._sweep_header(
            row, "Figure 3: motor power vs maximum cruise speed (eq. 4)",
            "Vehicle with the candidate battery (W = W0 + W_b), on environment.grade. The red line marks "
            "requirements.cruise_speed and the rated motor power it needs.",
            ["Grid position [-]", "Speed V [m/s]", "Speed [km/h]", "Speed [mph]", "Motor power [kW]",
             "Motor power [hp]", "Battery power [kW]"])
        first = row
        speeds = {1: sw["speed"], 2: sw["speed"] * 3.6, 3: sw["speed"] / MPS_PER_MPH}
        axis_fmt = b.axis(b.f_formula, speeds[x_col])
        for i, s in enumerate(sw["position"]):
            ws.write_number(row, 0, float(s), b.f_layout)
            pos = xl_rowcol_to_cell(row, 0, col_abs=True)
            v = xl_rowcol_to_cell(row, 1, col_abs=True)
            p = xl_rowcol_to_cell(row, 4, col_abs=True)
            fmts = {c: (axis_fmt if c == x_col else b.f_formula) for c in (1, 2, 3)}
            b.formula(ws, row, 1, f"=studies_fig3_speed_min+(studies_fig3_speed_max-studies_fig3_speed_min)*{pos}",
                      sw["speed"][i], fmts[1])
            b.formula(ws, row, 2, f"={v}*3.6", sw["speed"][i] * 3.6, fmts[2])
            b.formula(ws, row, 3, f"={v}/{constant(MPS_PER_MPH, 15)}", sw["speed"][i] / MPS_PER_MPH, fmts[3])
            ws.axis_cells.add((row, x_col))
            b.formula(ws, row, 4, f"=({drag_formula(v, self.measured_road_load)}"
                      f"+rolling_resistance+cruise_grade_force)*{v}/1000",
                      sw["motor_power"][i], b.f_formula)
            b.formula(ws, row, 5, f"={p}/{constant(W_PER_HP / 1000, 15)}", sw["motor_power"][i] * 1000 / W_PER_HP,
                      b.f_formula)
            b.formula(ws, row, 6, f"={p}/drivetrain_efficiency", sw["battery_power"][i], b.f_formula)
            row += 1
        last = row - 1
        # the requirement: a vertical line at the cruise speed up to the rated motor power
        conv = {1: "", 2: "*3.6", 3: f"/{MPS_PER_MPH!r}"}[x_col]
        v_req = self.si["requirements_cruise_speed"] * {1: 1.0, 2: 3.6, 3: 1 / MPS_PER_MPH}[x_col]
        ws.write_string(row, 0, "Requirement:", b.f_name)
        line = row
        for k, (pf, pv) in enumerate((("=0", 0.0), ("=cruise_motor_power", self.r["cruise_motor_power"]))):
            b.formula(ws, row + k, x_col, f"=requirements_cruise_speed{conv}", v_req, axis_fmt)
            ws.axis_cells.add((row + k, x_col))
            b.formula(ws, row + k, 4, pf, pv, b.f_formula)
        row += 2
        self.fig3_line = (line, x_col)

        def make(size=(620, 380)):
            chart = self._power_chart_object(first, last, x_col, (4, 6), "Fig. 3: Power vs maximum cruise speed",
                                             f"Maximum cruise speed [{x_unit}]", {"min": 0}, size)
            chart.add_series({"name": "Cruise speed requirement", "categories": [SHEET_SWEEPS, line, x_col,
                                                                                line + 1, x_col],
                              "values": [SHEET_SWEEPS, line, 4, line + 1, 4],
                              "line": {"color": "#C00000", "width": 2, "dash_type": "dash"},
                              "marker": {"type": "none"}})
            return chart

        self.summary_charts["fig3"] = lambda: make((470, 300))
        ws.insert_chart(first, 8, make())
        return max(row, first + 20)

    def _fig4(self, row):
        b, ws = self.b, self.ws_sweeps
        sw = steady.fig4_sweep(self.si)
        row = self._sweep_header(
            row, "Figure 4: motor and battery power vs battery mass, at the maximum cruise speed (eq. 4)",
            "The paper: 500 to 1500 lb of battery changes the power by about 5 %.",
            ["Grid position [-]", "Battery mass W_b [kg]", "Battery mass [lb]", "Vehicle mass W [kg]",
             "Motor power [kW]", "Battery power [kW]", "Change vs first row [%]"])
        first = row
        for i, s in enumerate(sw["position"]):
            ws.write_number(row, 0, float(s), b.f_layout)
            pos = xl_rowcol_to_cell(row, 0, col_abs=True)
            mb = xl_rowcol_to_cell(row, 1, col_abs=True)
            mt = xl_rowcol_to_cell(row, 3, col_abs=True)
            p = xl_rowcol_to_cell(row, 4, col_abs=True)
            p0 = xl_rowcol_to_cell(first, 4, row_abs=True, col_abs=True)
            b.formula(ws, row, 1, f"=studies_fig4_battery_mass_min+(studies_fig4_battery_mass_max"
                      f"-studies_fig4_battery_mass_min)*{pos}", sw["battery_mass"][i], b.f_formula)
            b.formula(ws, row, 2, f"={mb}/{constant(KG_PER_LB, 15)}", sw["battery_mass"][i] / KG_PER_LB,
                      b.f_formula)
            b.formula(ws, row, 3, f"=vehicle_mass+{mb}", sw["total_mass"][i], b.f_formula)
            b.formula(ws, row, 4, f"=(cruise_drag_force+{rolling_formula(mt, self.measured_road_load)}"
                      f"+{mt}*environment_gravity*SIN(environment_grade))"
                      f"*requirements_cruise_speed/1000", sw["motor_power"][i], b.f_formula)
            b.formula(ws, row, 5, f"={p}/drivetrain_efficiency", sw["battery_power"][i], b.f_formula)
            b.formula(ws, row, 6, f"=({p}/{p0}-1)*100", (sw["motor_power"][i] / sw["motor_power"][0] - 1) * 100,
                      b.f_formula)
            row += 1
        last = row - 1
        self._power_chart(first, last, 1, (4, 5), "Fig. 4: Power at the maximum cruise speed vs battery mass",
                          "Battery mass W_b [kg]", {"min": 0})
        return max(row, first + 20)

    def _power_chart_object(self, first, last, x_col, y_cols, title, x_name, y_extra, size=(620, 380)):
        """A chart of motor and battery power (columns ``y_cols``) against column ``x_col`` of Sweeps."""
        chart = self.b.wb.add_chart({"type": "scatter", "subtype": "straight_with_markers"})
        for name, col in zip(("Motor power", "Battery power"), y_cols):
            chart.add_series({"name": name, "categories": [SHEET_SWEEPS, first, x_col, last, x_col],
                              "values": [SHEET_SWEEPS, first, col, last, col]})
        chart.set_title({"name": title, "name_font": {"size": 11 if size[0] < 600 else 14}})
        chart.set_x_axis({"name": x_name})
        chart.set_y_axis({"name": "Power [kW]", **y_extra})
        chart.set_legend({"position": "bottom"})
        chart.set_size({"width": size[0], "height": size[1]})
        return chart

    def _power_chart(self, first, last, x_col, y_cols, title, x_name, y_extra):
        """Motor and battery power (columns ``y_cols``) against column ``x_col``, beside the table."""
        chart = self._power_chart_object(first, last, x_col, y_cols, title, x_name, y_extra)
        self.ws_sweeps.insert_chart(first, 8, chart)

    # ------------------------------------------------------------------ checks
    def write_checks(self):
        b, ws, r = self.b, self.ws_checks, self.r
        ws.set_column("A:A", 70)
        ws.set_column("B:B", 10)
        ws.set_column("C:C", 80)
        row = CHECKS.header_row
        for col, h in enumerate(["Check", "OK?", "What it tests"]):
            ws.write_string(row, col, h, b.f_header)
        row += 1
        first = row
        checks = []
        for item in self.inputs.all_items():
            what = (f"{item.field.key} is one of {', '.join(item.field.choices)}" if item.field.dimension == "choice"
                    else f"{item.field.key} {describe_bounds(item.field)}")
            unit_cell = None
            if item.unit and item.name in self.input_cells:
                input_row, _ = self.input_cells[item.name]
                unit_cell = f"{SHEET_INPUTS}!${letter(INPUTS.unit)}${input_row + 1}"
                what += f"; its unit is still {item.unit} (a unit edit needs evbook build --from)"
            checks.append((f"Input {item.field.key} is valid", _validity_formula(item.name, item.field, unit_cell,
                                                                                  item.unit),
                           _validity_value(item), what))
        closes = steady.closures(self.si, self.model) if self.inputs.has_range else None
        if self.measured_road_load:
            checks.append(("Measured road load A + B V + C V^2 is positive at every speed",
                           "=OR(vehicle_road_load_b>=0,vehicle_road_load_b^2<4*vehicle_road_load_a*vehicle_road_load_c)",
                           coastdown.rolling_root_free(*(self.si[f"vehicle_road_load_{k}"] for k in "abc")),
                           "B >= 0, or B^2 < 4 A C for a negative B (vehicle.road_load)"))
        checks += [
            ("Eq. 15 closes: the minimum battery mass drives exactly the range (eq. 11)",
             "=IF(AND(range_feasible,N(required_battery_mass)>0),ABS(drivetrain_efficiency*required_battery_mass*battery_specific_energy"
             "/(range_drag_force+resistance_per_mass*(vehicle_mass+required_battery_mass))-requirements_range)"
             "<=1E-9*requirements_range,TRUE)", closes["eq15_closes"],
             "Recomputes eq. 11 with W_b from eq. 15 (relative tolerance 1e-9)"),
            ("Eq. 16 closes: the minimum specific energy drives exactly the range (eq. 11)",
             "=IF(ISNUMBER(required_specific_energy),ABS(drivetrain_efficiency*battery_mass*required_specific_energy"
             "/range_road_load-requirements_range)<=1E-9*requirements_range,TRUE)", closes["eq16_closes"],
             "Recomputes eq. 11 with D_se from eq. 16 (relative tolerance 1e-9)"),
            ("Road load over the trip is positive (the range model applies)", "=range_road_load>0",
             closes["road_load_positive"], "D_A + R_x + W_x* > 0 at the range speed and average slope"),
            ("Energy (eqs. 7, 8) and distance (eq. 11) verdicts agree",
             "=IF(ISNUMBER(max_distance),(trip_energy<=available_energy)=(max_distance>=requirements_range),TRUE)",
             closes["verdicts_agree"],
             "E <= E_T exactly when d_max >= d"),
        ] if closes is not None else []     # no range closures in a dynamics-only study
        if self.dynamic is not None:
            checks.append(("Python-computed results are up to date with the inputs", "=NOT(dynamic_results_stale)",
                           True, "FALSE after editing an input of the dynamic model: rerun evbook build --from "
                                 "this file"))
        if self.cycles is not None:
            checks.append(("Drive-cycle trace following is up to date with the inputs", "=NOT(cycles_results_stale)",
                           True, "FALSE after editing an input of the trace-following check (Cycles sheet): rerun "
                                 "evbook build --from this file"))
        c = CHECKS
        for label, formula, value, what in checks:
            ws.write_string(row, c.label, label, b.f_text)
            b.formula(ws, row, c.value, formula, value, b.f_check, guard="FALSE")
            ws.write_string(row, c.what, what, b.f_name)
            row += 1
        last = row - 1
        b.colour_bool(ws, first, c.value, last, c.value)
        self.checks_value = all(ch[2] for ch in checks)
        ws.write_string(c.master_row, c.label, "Master check: every check below is TRUE", b.f_subtitle)
        b.formula(ws, c.master_row, c.value,
                  f"=AND({xl_rowcol_to_cell(first, c.value)}:{xl_rowcol_to_cell(last, c.value)})",
                  self.checks_value, b.f_check)
        b.define("checks_master", SHEET_CHECKS, c.master_row, c.value, unit="TRUE/FALSE")
        b.colour_bool(ws, c.master_row, c.value)
        n_stale = sum("_results_stale" in ch[1] for ch in checks)     # the staleness checks come last
        if n_stale and len(checks) > n_stale:     # every check but the staleness flags: stale is not broken
            ws.write_string(c.master_row, c.what, "(the banner of each sheet reads STALE – rebuild when only the "
                                                  "staleness checks fail)", b.f_name)
            b.formula(ws, c.master_row, c.what + 1,
                      f"=AND({xl_rowcol_to_cell(first, c.value)}:{xl_rowcol_to_cell(last - n_stale, c.value)})",
                      all(ch[2] for ch in checks[:-n_stale]), b.f_check)
            b.define("checks_model", SHEET_CHECKS, c.master_row, c.what + 1, unit="TRUE/FALSE")

    # --------------------------------------------------------------------- key
    def write_key(self):
        b, ws = self.b, self.ws_key
        ws.set_column("A:A", 26)
        ws.set_column("B:B", 100)
        ws.write_string(KEY.name_row, KEY.name_col - 1, "Vehicle", b.f_subtitle)
        ws.write_string(KEY.name_row, KEY.name_col, self.inputs.name, b.f_input_text)
        b.define("evbook_name", SHEET_KEY, KEY.name_row, KEY.name_col, unit="text")
        row = 4
        if self.inputs.notes:
            ws.write_string(row, 0, "Notes", b.f_subtitle)
            ws.write_string(row, 1, self.inputs.notes, b.f_wrap)
            b.define("evbook_notes", SHEET_KEY, row, 1, unit="text")
            ws.set_row(row, row_height(self.inputs.notes))
            row += 1
        ws.write_string(row, 0, "Built from", b.f_subtitle)
        ws.write_string(row, 1, f"{self.inputs.source or '-'} by evbook {__version__}", b.f_text)
        row += 1
        ws.write_string(row, 0, "Method", b.f_subtitle)
        ws.write_string(row, 1, "First-principle models of 'Requirement Development for Electrical Vehicles Using "
                        "Simulation Tools': steady state (eqs. 1-16) as live formulas; dynamic 0-60 mph "
                        "(eqs. 17-23) computed in Python at build time.", b.f_wrap)
        ws.set_row(row, 30)
        row += 2
        ws.write_string(row, 0, "Sheets", b.f_subtitle)
        row += 1
        sheets = [
            (SHEET_SUMMARY, "The design review on one page: requirements as typed, component requirements vs the "
                            "candidate (PASS/FAIL/STALE), the master check, Figs. 3, 8 and 9"),
            (SHEET_INPUTS, "Every input: value and unit as given (edit here), SI value (named cell), YAML key, source"),
            (SHEET_CALC, "Steady-state calculations, one block per equation, as live formulas over the input names"),
            (SHEET_REQ, "Vehicle requirements -> component requirements, the candidate's value, margin, PASS/FAIL; "
                        "the output names"),
            (SHEET_SWEEPS, "The sweeps of the paper's Figures 2, 3 and 4 as live formula tables with charts"),
            (SHEET_CHECKS, "Input validity and equation closure checks; the master check"),
        ]
        sheets += list(getattr(self, "extra_sheets", []))
        sheets.append((SHEET_NAMES, "Every defined name, the cell it refers to and the unit of its value"))
        for name, what in sheets:
            ws.write_url(row, 0, f"internal:'{name}'!A1", b.f_link, string=name)
            ws.write_string(row, 1, what, b.f_text)
            row += 1
        row += 1
        ws.write_string(row, 0, "Colour key", b.f_subtitle)
        row += 1
        ws.write_string(row, 0, "input", b.f_input)
        ws.write_string(row, 1, "An input: blue on yellow. Edit these (Inputs column C) and everything live updates.",
                        b.f_text)
        row += 1
        ws.write_string(row, 0, "formula", b.f_formula)
        ws.write_string(row, 1, "A live formula (black on white): do not overwrite; it recalculates from the inputs.",
                        b.f_text)
        row += 1
        ws.write_string(row, 0, "Python-computed", b.f_python)
        ws.write_string(row, 1, "Computed by evbook in Python at build time (dynamic model): does NOT follow edits; "
                        "evbook build --from this workbook refreshes it.", b.f_text)
        row += 1
        ws.write_string(row, 0, "rebuild-only input", b.wb.add_format({"bg_color": REBUILD_FILL,
                                                                       "font_color": COLOURS["input_font"]}))
        ws.write_string(row, 1, "An input that takes effect only on a rebuild (blue on orange): the motor table, the "
                        "table lengths (points) and the studies.sweeps / studies.sensitivity definitions. Editing "
                        "one marks the Python results stale.", b.f_text)
        row += 1
        ws.write_string(row, 0, "stale Python result", b.wb.add_format({"bg_color": STALE_FILL,
                                                                        "font_color": STALE_FONT, "italic": True}))
        ws.write_string(row, 1, "A Python-computed value greyed out because an input it depends on changed: it no "
                        "longer belongs to these inputs; rebuild (evbook build --from this workbook). The master "
                        "check then reads STALE – rebuild (FALSE means a check of the model fails).", b.f_text)
        row += 1
        ws.write_string(row, 0, "TRUE / PASS", b.f_ok)
        ws.write_string(row, 1, "A check that holds, or a requirement met.", b.f_text)
        row += 1
        ws.write_string(row, 0, "FALSE / FAIL", b.f_bad)
        ws.write_string(row, 1, "A check that fails, or a requirement not met. STALE: a Python-computed result whose "
                        "inputs changed since the build.", b.f_text)
        row += 1
        ws.write_string(row, 0, "n/a: see Checks", b.f_text)
        ws.write_string(row, 1, "A result that has no meaning for the inputs as they stand (a cleared cell, an "
                        "efficiency of 0): the Checks sheet names the input that is wrong.", b.f_text)
        row += 2
        ws.write_string(row, 0, "How to edit", b.f_subtitle)
        row += 1
        for line in (
            "1. Change a yellow cell on Inputs (column C), in the unit shown in column D. Data validation rejects "
            "values outside the allowed range.",
            "2. Every formula updates: SteadyState, Requirements, Sweeps, Checks. Check the master check above.",
            "3. Python-computed results (if any) keep the values of the build and read STALE once an input they "
            "depend on changes: rerun evbook build --from this workbook to refresh them.",
            "4. Units are in column D as text: changing a unit needs evbook build --from this workbook (the Checks "
            "sheet flags a unit edit).",
            "Units: SI inside (kg, m, s, N, W, J, rad); results shown in kW, kWh, km, MJ/kg with US units beside.",
        ):
            ws.write_string(row, 0, "", b.f_text)
            ws.write_string(row, 1, line, b.f_wrap)
            ws.set_row(row, row_height(line))
            row += 1

    def write_names(self):
        """The Names sheet: every defined name, the cell it refers to and the unit of its value."""
        b = self.b
        ws = b.add_sheet(SHEET_NAMES)
        ws.set_column("A:A", 42)
        ws.set_column("B:B", 30)
        ws.set_column("C:C", 14)
        ws.write_string(3, 0, "Every defined name of this workbook (inputs: the SI cell; outputs: the contract names "
                              "of the README). evbook diff shows these units.", b.f_name)
        for col, h in zip((NAMES.name, NAMES.ref, NAMES.unit), ["Defined name", "Refers to", "Unit"]):
            ws.write_string(NAMES.header_row, col, h, b.f_header)
        for i, name in enumerate(sorted(b.names)):
            ws.write_string(NAMES.first_row + i, NAMES.name, name, b.f_text)
            ws.write_string(NAMES.first_row + i, NAMES.ref, b.names[name], b.f_text)
            ws.write_string(NAMES.first_row + i, NAMES.unit, b.units.get(name, "-"), b.f_text)
        self.extra_titles[ws] = "Defined names and their units"
        self.names_sheet = ws

    def write_banners(self):
        titles = {
            self.ws_summary: f"Summary: {self.inputs.name}",
            self.ws_key: f"evbook requirements workbook: {self.inputs.name}",
            self.ws_inputs: "Inputs",
            self.ws_calc: "Steady-state model (paper Section II, eqs. 1-16), live formulas",
            self.ws_req: "Requirements: vehicle level -> component level",
            self.ws_sweeps: "Sweeps behind the paper's Figures 2, 3 and 4 (live formulas)",
            self.ws_checks: "Checks",
        }
        titles.update(getattr(self, "extra_titles", {}))
        for ws, title in titles.items():
            self.b.master_banner(ws, title, self.checks_value)


    def page_setup(self) -> dict:
        """Per-sheet options of :meth:`Book.finish`: header rows to repeat, portrait sheets, fitting."""
        out = {
            SHEET_SUMMARY: {"header_rows": None},
            SHEET_KEY: {"fit": {"max_width": 100}},
            SHEET_INPUTS: {"header_rows": (5, 5)},
            SHEET_CALC: {"header_rows": (3, 3)},
            SHEET_REQ: {"header_rows": (3, 3)},
            SHEET_CHECKS: {"header_rows": (3, 3), "fit": {"max_width": 110}},
            SHEET_NAMES: {"header_rows": (5, 5), "landscape": False},
            SHEET_TRACE: {"header_rows": (5, 5)},
        }
        summary = getattr(self, "summary_header", None)
        if summary:
            out[SHEET_SUMMARY] = {"header_rows": None}
        return out


def _shown(value):
    """A number as a cell shows it: ``"n/a"`` where the model has nan (the quantity does not exist)."""
    return NOT_AVAILABLE if isinstance(value, float) and math.isnan(value) else value


def _conv_value(conv: str) -> float:
    """The factor of a '/x' or '*x' conversion suffix, as a divisor."""
    op, num = conv[0], float(conv[1:])
    return num if op == "/" else 1.0 / num


def render(inputs: Inputs, results: dict | None = None, dynamic=None, derived=None,
           studies=None, acceleration=None, cycles=None, package: bool = True) -> tuple[bytes, Book]:
    """Lay out the whole workbook in memory and return its bytes.

    ``dynamic`` is a :class:`evbook.model.dynamic.DynamicResults` (or None
    for a workbook without the dynamic sheets). ``package=False`` lays out
    the cells only (``evbook check`` reads them from the Book) and returns
    no bytes: the zip is never written.
    """
    if results is None:
        results = steady.steady_state(inputs.si)
    results = dict(results)
    buf = io.BytesIO()
    wb = xlsxwriter.Workbook(buf, {"in_memory": True, "strings_to_formulas": False,
                                   "strings_to_numbers": False, "strings_to_urls": False})
    book = Book(wb)
    if cycles is None and inputs.cycles:
        cycles = compute_cycles(inputs)
    w = Writer(book, inputs, results, dynamic, derived if dynamic is not None else None, studies, acceleration,
               cycles)
    w.write_inputs()
    w.write_steady_state()
    w.write_requirements()
    w.write_sweeps()
    w.write_checks()
    if dynamic is not None:
        write_dynamic(w, dynamic)
    if cycles is not None:
        write_cycles(w, cycles)
    if studies is not None:
        if inputs.studies.sweeps:
            write_studies(w, studies)
        if inputs.studies.sensitivity:
            write_sensitivity(w, studies)
    write_summary(w)
    w.write_key()
    w.write_names()
    w.write_banners()
    write_record(book, inputs)          # the hidden record of what this build wrote
    book.print_report = book.finish(inputs.name, w.page_setup())
    if not package:
        return b"", book
    wb.close()
    return buf.getvalue(), book
