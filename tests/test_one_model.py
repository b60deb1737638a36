"""One vehicle model for every powertrain: the same output names wherever the inputs are the same.

A matrix over the motor's form (the paper's table, a datasheet) x the driven axle (front, rear, all) x
with and without the optional acceleration targets. Each cell is rendered in memory; its outputs are the
defined names that are not inputs (not on the Inputs sheet). Expected: every cell has the outputs of the
paper's F-150 (rear, table motor); a motor per axle adds exactly the torque of each axle's motor; each
acceleration target adds exactly its own names (``acceleration_<from>_<to>_*``). Nothing else differs.
"""

from __future__ import annotations

import copy
import itertools

import pytest
import yaml

from evbook.io.loader import loads
from evbook.model.pipeline import compute_models
from evbook.workbook.layout import SHEET_INPUTS
from evbook.workbook.writer import render
from vehicles import template_data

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
    _, book = render(inputs, m.results, m.dynamic, m.derived, m.studies, m.acceleration, m.cycles,
                     package=False, layout=False)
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
    per_axle = {"peak_front_motor_torque", "peak_rear_motor_torque"}
    target_names = {f"acceleration_{a}_{b}_{what}" for a, b in (("0mph", "60mph"), ("50mph", "70mph"))
                    for what in ("time", "required_battery_power", "required_torque_scale")}
    for (form, axle, targets), names in matrix.items():
        expected = set(paper) | (per_axle if axle == "all" else set()) | (target_names if targets else set())
        assert names == expected, (form, axle, targets, sorted(names ^ expected))


def test_no_old_powertrain_names(matrix):
    for names in matrix.values():
        assert not {"powertrain_top_speed", "powertrain_gear_ratio_max"} & names
