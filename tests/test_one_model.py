"""One vehicle model for every powertrain: the same output names wherever the inputs are the same.

A matrix over the motor's form (the paper's table, a datasheet) x the driven axle (front, rear, all) x
with and without the optional acceleration targets. Each cell is rendered in memory; its outputs are the
defined names that are not inputs (not on the Inputs sheet). Expected: every cell has the outputs of the
paper's F-150 (rear, table motor); a motor per axle adds exactly the torque of each axle's motor and the
window of each axle's own gear ratio (with its PASS/FAIL); each
acceleration target adds exactly its own names (``acceleration_<from>_<to>_*``). Nothing else differs.
"""

from __future__ import annotations

import copy
import itertools

import numpy as np
import pytest
import yaml

from evbook.io.loader import loads
from evbook.model.pipeline import compute_models
from evbook.workbook.addresses import SHEET_INPUTS
from evbook.workbook.writer import render
from vehicles import template_data, write_yaml
from evbook.model.vehicle_parameters import vehicle_of

TABLE = template_data()["motor"]                         # the F-150's motor table (the paper's form)
DATASHEET = {"description": "datasheet motor (a test vehicle)", "peak_torque": "350 N*m",
             "peak_power": "128 kW", "max_speed": "12000 rpm", "efficiency": 0.9}
TARGETS = [{"from": "0 mph", "to": "60 mph", "within": "10 s"}, {"from": "50 mph", "to": "70 mph", "within": "6 s"}]

#: Names an input form brings with it but that are not outputs: the rebuild record of the motor blocks.
INPUT_RECORDS = {"powertrain_spec"}


def _vehicle(form, axle, targets):
    data = template_data()
    data.pop("studies", None)                              # the studies' outputs are the same for every cell
    data.pop("cycles", None)
    data["requirements"].pop("range_cycle", None)
    motor = copy.deepcopy(TABLE if form == "table" else DATASHEET)
    data["vehicle"]["driven_axle"] = axle
    if axle == "all":
        del data["motor"]
        data["front_motor"], data["rear_motor"] = motor, copy.deepcopy(motor)      # no YAML anchors
    else:
        data["motor"] = motor
    if targets:
        data["requirements"]["acceleration"] = TARGETS
    return data


def _outputs(data):
    inputs = loads(yaml.safe_dump(data, sort_keys=False), source="matrix.yaml")
    m = compute_models(inputs)
    _, book = render(inputs, m, package=False, layout=False)
    return {n for n, ref in book.names.items() if not ref.startswith(f"'{SHEET_INPUTS}'!")} - INPUT_RECORDS


CELLS = list(itertools.product(("table", "datasheet"), ("rear", "front", "all"), (False, True)))


@pytest.fixture(scope="module")
def matrix():
    return {cell: _outputs(_vehicle(*cell)) for cell in CELLS}


def test_every_powertrain_has_the_paper_vehicles_outputs(matrix):
    paper = matrix[("table", "rear", False)]
    # the paper's F-150 outputs that the table lists as missing for datasheet and AWD vehicles before
    for name in ("zero_to_sixty_time", "zero_to_sixty_required_battery_power", "zero_to_sixty_required_torque_scale",
                 "gear_ratio_min", "gear_ratio_max", "top_speed", "max_grade_at_speed", "max_start_grade",
                 "rated_motor_torque", "peak_motor_torque", "peak_motor_power", "peak_battery_power",
                 "peak_battery_current", "zero_to_sixty_margin", "zero_to_sixty_status"):
        assert name in paper, name
    per_axle = {"peak_front_motor_torque", "peak_rear_motor_torque",
                *(f"{pre}{axle}_gear_ratio_{edge}" for axle in ("front", "rear") for edge in ("min", "max")
                  for pre in ("", "req_status_"))}
    target_names = {f"acceleration_{a}_{b}_{what}" for a, b in (("0mph", "60mph"), ("50mph", "70mph"))
                    for what in ("time", "required_battery_power", "required_torque_scale")}
    # each target's rows carry their margin and verdict as names too, like every verdict of the Requirements sheet
    target_names |= {f"req_{part}_{name}" for name in target_names for part in ("margin", "status")}
    # and each target's live time (LiveRun sheet) with its margin and verdict, beside the Python one
    target_names |= {f"live_acceleration_{a}_{b}_{what}" for a, b in (("0mph", "60mph"), ("50mph", "70mph"))
                     for what in ("time", "margin", "status")}
    # the LiveRun sheet's gear of each driven axle is named by the axle (live_run_rear_gear_ratio ...)
    def live_gears(axle):
        return {f"live_run_{a}_gear_{k}" for a in (("front", "rear") if axle == "all" else (axle,))
                for k in ("ratio", "efficiency")}

    for (form, axle, targets), names in matrix.items():
        expected = ((set(paper) - live_gears("rear")) | live_gears(axle) | (per_axle if axle == "all" else set())
                    | (target_names if targets else set()))
        assert names == expected, (form, axle, targets, sorted(names ^ expected))


def test_no_old_powertrain_names(matrix):
    for names in matrix.values():
        assert not {"powertrain_top_speed", "powertrain_gear_ratio_max"} & names


def test_a_table_and_a_datasheet_motor_of_the_same_curve_give_the_same_results():
    """The two motor forms are one curve object to the model: where they describe the same torque the
    results are the same to 1e-9. A datasheet's hyperbola T = P/omega cannot be a table's straight rows, so
    the battery here caps both motors below their curves at every speed above 1,000 rpm, where the table
    (rows at 0, 1000 and 3500 rpm and the datasheet's kinks) and the hyperbola differ; below it both are
    the flat 350 N*m. Every forward output (the run, its trace, the Fig. 9 sweep, the top speed, the
    grades, the drive cycles) must then agree."""
    import math

    from evbook.model.acceleration import powertrain_of
    from evbook.physics import derive, powertrain as pt
    from evbook.physics.powertrain_run import zero_to_sixty

    rpm = math.pi / 30
    data = template_data()
    data["battery"]["max_power"] = "35 kW"        # 350 N*m at 1000 rpm is 36.7 kW: capped above ~950 rpm
    datasheet = dict(DATASHEET, efficiency=0.9)
    data["motor"] = datasheet
    ds = loads(yaml.safe_dump(data, sort_keys=False), source="datasheet.yaml")
    w_b, w_max = 128e3 / 350.0, 12000 * rpm
    rows = [[0.0, 350.0, 0.9], [1000 * rpm, 350.0, 0.9], [w_b, 350.0, 0.9], [w_max, 128e3 / w_max, 0.9]]
    data["motor"] = {"description": "the datasheet's kinks as rows", "speed_unit": "rad/s", "torque_unit": "N*m",
                     "curve": rows}
    tb = loads(yaml.safe_dump(data, sort_keys=False), source="table.yaml")
    assert isinstance(powertrain_of(tb).rear, pt.TableMotor) and isinstance(powertrain_of(ds).rear, pt.DatasheetMotor)
    runs = {}
    for key, inp in (("table", tb), ("datasheet", ds)):
        si, P = inp.si, powertrain_of(inp)
        run, trace = zero_to_sixty(vehicle_of(si), P)
        st = pt.state(pt.parameters(vehicle_of(si))[0], P, np.linspace(0.5, 40.0, 200))
        runs[key] = (run, trace, st, pt.acceleration_runs(vehicle_of(si), P, battery_mass=np.linspace(100, 900, 9)),
                     derive.top_speed(vehicle_of(si), P),
                     derive.gradeability(vehicle_of(si), P, si["requirements_grade_speed"], si["requirements_grade"]))
    (r1, t1, s1, f1, v1, g1), (r2, t2, s2, f2, v2, g2) = runs["table"], runs["datasheet"]
    assert np.all(s1["capped"][s1["motor_speed"] > 1000 * rpm])          # the cap holds where the curves differ
    for field in ("time_to_60", "distance", "traction_limited_share", "peak_motor_torque", "peak_motor_power",
                  "peak_battery_power", "peak_battery_current"):
        assert getattr(r1, field) == pytest.approx(getattr(r2, field), rel=1e-9, abs=1e-12), field
    for field in ("speed", "acceleration", "motor_torque", "tractive_force", "battery_power", "rear_normal_load"):
        np.testing.assert_allclose(getattr(t1, field), getattr(t2, field), rtol=1e-9, atol=1e-9, err_msg=field)
    np.testing.assert_allclose(s1["tractive_force"], s2["tractive_force"], rtol=1e-12)
    np.testing.assert_allclose(f1.time, f2.time, rtol=1e-9)
    assert v1.speed == pytest.approx(v2.speed, rel=1e-9) and v1.limited_by == v2.limited_by
    assert g1.at_speed.slope == pytest.approx(g2.at_speed.slope, rel=1e-9)
    assert g1.start.slope == pytest.approx(g2.start.slope, rel=1e-9)


@pytest.mark.slow
def test_front_and_rear_ratios_of_their_own_give_a_window_per_axle_and_no_shared_one(tmp_path):
    """An AWD vehicle whose axles have reduction gears of their own: the same output names as the AWD cell
    of the matrix; the shared ratio's window is n/a (neither PASS nor FAIL); each axle's window is a number
    with its verdict; the workbook's formulas, recomputed by the check, agree with their cached values."""
    from evbook.api import build_workbook
    from evbook.verify.check import check_workbook
    from _xlsx import named_values

    data = _vehicle("datasheet", "all", False)
    data["front_motor"]["gear_ratio"], data["rear_motor"]["gear_ratio"] = 8.0, 10.0
    assert _outputs(data) == _outputs(_vehicle("datasheet", "all", False))
    path = tmp_path / "own_ratios.xlsx"
    build_workbook(write_yaml(tmp_path / "vehicle.yaml", data), path)
    values = named_values(path)
    assert values["gear_ratio_min"].startswith("n/a") and values["req_status_gear_ratio_min"] == "n/a"
    assert values["req_status_gear_ratio_max"] == "n/a"
    for axle, own in (("front", 8.0), ("rear", 10.0)):
        lo, hi = values[f"{axle}_gear_ratio_min"], values[f"{axle}_gear_ratio_max"]
        assert 0 <= lo < hi
        expected = "PASS" if lo <= own <= hi else "FAIL"
        assert (values[f"req_status_{axle}_gear_ratio_min"] == "PASS" and
                values[f"req_status_{axle}_gear_ratio_max"] == "PASS") == (expected == "PASS")
    report = check_workbook(path, engine="xleval")
    assert report.ok, report.text()

