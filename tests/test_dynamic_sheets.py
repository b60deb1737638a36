"""The dynamic sheets: names, Python-computed styling, trace, Fig. 9, staleness."""

from __future__ import annotations

import math

import openpyxl
import pytest
from click.testing import CliRunner

import _time_oracle as dynamics
from evbook.io import loader as inputs_mod
from evbook.cli import main
from evbook.verify.engines import defined_names
from evbook.workbook.book import COLOURS
from _xlsx import charts_on_sheet
from vehicles import TEMPLATE, variant, write_yaml

SIXTY_MPH = 60 * 0.44704      # m/s, exact


def _cell(wb, name):
    (sheet, ref), = list(wb.defined_names[name].destinations)
    return wb[sheet][ref.replace("$", "")]


def _range(wb, name):
    (sheet, ref), = list(wb.defined_names[name].destinations)
    return [row[0] for row in wb[sheet][ref.replace("$", "")]]


@pytest.fixture(scope="module")
def books(built_books):
    path = built_books["f150"][1]
    return path, openpyxl.load_workbook(path), openpyxl.load_workbook(path, data_only=True)


def test_summary_names_hold_the_simulation(books):
    _, wf, wv = books
    inp = inputs_mod.load(TEMPLATE)
    # an independent integrator (Dormand-Prince in time, converged): the workbook's quadrature agrees to 1e-9 s
    run = dynamics.simulate_zero_to_sixty(inp.si, inp.motor, rtol=1e-12, atol=1e-12)
    assert _cell(wv, "zero_to_sixty_time").value == pytest.approx(run.time_to_60, abs=1e-9)
    assert _cell(wv, "peak_motor_power").value == pytest.approx(run.peak_motor_power / 1000)     # kW
    assert _cell(wv, "peak_battery_power").value == pytest.approx(run.peak_battery_power / 1000)
    assert _cell(wv, "peak_battery_current").value == pytest.approx(run.peak_battery_current)
    assert _cell(wv, "peak_motor_torque").value == pytest.approx(run.peak_motor_torque)
    # by hand: the battery cap is 140 kW, and 140 kW / 300 V = 466.7 A
    assert _cell(wv, "peak_battery_power").value <= 140 + 1e-6
    assert _cell(wv, "peak_battery_current").value <= 140e3 / 300 + 1e-6
    # against the requirement (10 s): margin and status are live formulas
    assert _cell(wf, "zero_to_sixty_margin").value.startswith("=")
    assert _cell(wv, "zero_to_sixty_margin").value == pytest.approx(10 - run.time_to_60)
    assert _cell(wv, "zero_to_sixty_status").value == "PASS"


def test_motor_table_names_in_si(books):
    _, _, wv = books
    speeds = [c.value for c in _range(wv, "motor_speed")]
    torques = [c.value for c in _range(wv, "motor_torque")]
    effs = [c.value for c in _range(wv, "motor_efficiency")]
    assert len(speeds) == len(torques) == len(effs) == 9
    # the template's last row: 12000 rpm = 12000 * 2 pi / 60 rad/s, 95 N*m, 0.89
    assert speeds[-1] == pytest.approx(12000 * 2 * math.pi / 60, rel=1e-12)
    assert torques[-1] == 95 and effs[-1] == 0.89


def test_python_cells_are_styled_apart_from_formulas(books):
    _, wf, _ = books
    python_fill = COLOURS["python_fill"].lstrip("#").upper()
    t60 = _cell(wf, "zero_to_sixty_time")
    assert not str(t60.value).startswith("=")
    assert t60.fill.fgColor.rgb.endswith(python_fill)
    margin = _cell(wf, "zero_to_sixty_margin")
    assert not (margin.fill.fgColor.rgb or "").endswith(python_fill)
    key = " ".join(str(c.value) for row in wf["Key"].iter_rows() for c in row if c.value)
    assert "Python-computed" in key and "does NOT follow edits" in key


def test_trace_interval_and_end(books):
    _, wf, wv = books
    ws = wv["Trace"]
    rows = [r for r in ws.iter_rows(min_row=7, values_only=True) if r[0] is not None]
    times = [r[0] for r in rows]
    steps = [b - a for a, b in zip(times, times[1:])]
    assert all(abs(s - 0.05) < 1e-9 for s in steps[:-1]) and 0 < steps[-1] <= 0.05 + 1e-9
    assert times[-1] == pytest.approx(_cell(wv, "zero_to_sixty_time").value)
    assert rows[-1][1] == pytest.approx(SIXTY_MPH, rel=1e-6)          # m/s
    assert rows[-1][2] == pytest.approx(60, rel=1e-6)                 # mph
    assert rows[0][1] == 0.0
    assert charts_on_sheet(books[0], "Trace") == 1


def test_fig9_sweep_has_50_points_and_mass_slows(books):
    _, wf, wv = books
    ws = wv["Dynamic"]
    start = next(c.row for c in ws["A"] if c.value == "Figure 9: 0-60 mph time vs battery mass (Python, studies.fig9)")
    rows = []
    for r in ws.iter_rows(min_row=start + 2, max_col=2, values_only=True):
        if not isinstance(r[0], (int, float)):
            break                       # the table ends (the requirement line follows)
        rows.append(r)
    assert len(rows) >= 50
    assert rows[0][0] == pytest.approx(250 * 0.45359237) and rows[-1][0] == pytest.approx(2500 * 0.45359237)
    times = [t for _, t in rows]
    assert all(b > a for a, b in zip(times, times[1:]))     # the paper's Fig. 9: heavier, slower
    assert charts_on_sheet(books[0], "Dynamic") == 1


@pytest.fixture(scope="module")
def engine(f150_engine):
    return f150_engine


def _edit(path, name, value, row_in_table=None):
    sheet, ref = defined_names(path)[name]
    first = ref.split(":")[0]
    row = int(first.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ")) + (row_in_table or 0)
    col = "C" if row_in_table is None else "D"
    return {(sheet, f"{col}{row}"): value}


@pytest.mark.parametrize("name,value,row,stale", [
    ("battery_mass", 1200.0, None, True),
    ("drivetrain_gear_ratio", 9.0, None, True),
    ("vehicle_lift_coefficient", 0.3, None, True),
    ("motor_torque", 300.0, 2, True),          # a torque of the motor table
    ("requirements_range", 120.0, None, False),  # the range does not enter the 0-60 run
    ("requirements_zero_to_sixty", 8.0, None, True),   # the derived minimum battery power depends on it
    ("vehicle_rolling_resistance_coefficient", 0.012, None, True),
])
def test_staleness_flag_follows_edits(books, engine, name, value, row, stale):
    path = books[0]
    dn = defined_names(path)
    assert openpyxl.load_workbook(path, data_only=True)["Dynamic"][dn["dynamic_results_stale"][1]].value is False
    result = engine.calculate(_edit(path, name, value, row))
    assert result[dn["dynamic_results_stale"]] is stale


@pytest.mark.slow
def test_a_run_that_never_reaches_60_mph_says_so(tmp_path):
    y = write_yaml(tmp_path / "steep.yaml", variant(environment__grade="25 deg"))
    out = tmp_path / "steep.xlsx"
    result = CliRunner().invoke(main, ["build", str(y), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "warning: 0-60 mph: not reached" in result.output
    wv = openpyxl.load_workbook(out, data_only=True)
    assert _cell(wv, "zero_to_sixty_time").value.startswith("not reached: ")
    assert _cell(wv, "zero_to_sixty_status").value == "FAIL"
    assert _cell(wv, "zero_to_sixty_margin").value == "n/a"


def test_without_motor_no_dynamic_sheets(tmp_path):
    y = write_yaml(tmp_path / "nomotor.yaml", variant(motor=None))
    out = tmp_path / "nomotor.xlsx"
    assert CliRunner().invoke(main, ["build", str(y), "-o", str(out)]).exit_code == 0
    wb = openpyxl.load_workbook(out)
    assert "Dynamic" not in wb.sheetnames and "zero_to_sixty_time" not in wb.defined_names
