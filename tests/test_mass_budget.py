"""The conversion's mass budget: the donor minus the parts removed plus the parts added, its axle loads and ratings.

Expected values are hand calculations written here (moments about the front axle, the rigid body on two
supports), the paper's own vehicle (a budget that reproduces W0 = 4000 lb, W_b = 1000 lb and c/L = 0.55), and
the tests' own Dormand-Prince integration of the 0-60 run in time (tests/_time_oracle.py) for the effect of the
weight split on a traction-limited rear-drive truck (eq. 18).
"""

from __future__ import annotations

import copy
import math
import re

import numpy as np
import openpyxl
import pytest
from click.testing import CliRunner

from _time_oracle import simulate_zero_to_sixty
from _xlsx import named_values
from evbook.cli import main
from evbook.api import load, loads          # the inputs with what the budget sets (model.derived_inputs)
from evbook.io import loader
from evbook.model.pipeline import compute_models
from evbook.physics.mass_budget import axle_loads, mass_budget
from evbook.workbook.readback import read_inputs
from evbook.workbook.book_file import name_ref, open_workbook
from vehicles import template_data, write_yaml

LB = 0.45359237
L = 126 * 0.0254                       # the template's wheelbase [m]
BATTERY = 1000 * LB                    # the template's battery.mass [kg]

#: A budget of one part removed and one added (and the battery), with occupants and cargo.
TWO_PARTS = {
    "donor_curb_mass": "2000 kg", "donor_front_axle_share": 0.6, "gvwr": "3000 kg", "gawr_front": "1500 kg",
    "gawr_rear": "1400 kg", "battery_position": "2 m", "occupant_mass": "80 kg", "occupant_position": "1.2 m",
    "cargo_mass": "300 kg", "cargo_position": "3 m",
    "removed": [{"item": "Engine", "mass": "250 kg", "position": "0.2 m", "source": "scale ticket"}],
    "added": [{"item": "Motor", "mass": "80 kg", "position": "1 m"}],
}


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def _data(budget=None, **vehicle):
    """The F-150 template without its studies, with a mass budget instead of vehicle.mass and the weight split."""
    d = template_data()
    d.pop("studies", None)
    d["cycles"] = ["udds"]
    if budget is not None:
        del d["vehicle"]["mass"], d["vehicle"]["front_weight_fraction"]
        d["conversion"] = copy.deepcopy(budget)
    d["vehicle"].update(vehicle)
    return d


def _two_parts_by_hand(cargo_position=3.0):
    """The two-part budget by hand: masses [kg], moments about the front axle [kg m], axle loads (W_r = M / L).
    An axle's rating holds for whatever the vehicle carries: its load empty, with the occupants and laden, the
    heaviest of the three counts."""
    m_curb = 2000 - 250 + 80 + BATTERY
    M_curb = 2000 * (1 - 0.6) * L - 250 * 0.2 + 80 * 1.0 + BATTERY * 2.0
    m_driven, M_driven = m_curb + 80, M_curb + 80 * 1.2
    m_laden, M_laden = m_driven + 300, M_driven + 300 * cargo_position
    rear = {"curb": M_curb / L, "driven": M_driven / L, "laden": M_laden / L}
    front = {"curb": m_curb - rear["curb"], "driven": m_driven - rear["driven"], "laden": m_laden - rear["laden"]}
    heaviest_front, heaviest_rear = max(front.values()), max(rear.values())
    return {
        "weight_front_axle_max": heaviest_front, "weight_rear_axle_max": heaviest_rear,
        "weight_axle_load_min": min(min(front.values()), min(rear.values())),
        "weight_driven_front_axle": front["driven"],
        "weight_curb_mass": m_curb, "weight_curb_moment": M_curb, "weight_curb_rear_axle": rear["curb"],
        "weight_curb_front_axle": front["curb"], "weight_curb_cg_position": M_curb / m_curb,
        "weight_driven_mass": m_driven, "weight_laden_mass": m_laden,
        "weight_laden_rear_axle": rear["laden"], "weight_laden_front_axle": front["laden"],
        "vehicle_mass": m_driven - BATTERY, "vehicle_front_weight_fraction": front["driven"] / m_driven,
        "weight_gvwr_margin": 3000 - m_laden,
        "weight_gawr_front_margin": 1500 - heaviest_front,
        "weight_gawr_rear_margin": 1400 - heaviest_rear,
        "weight_donor_payload": 3000 - 2000, "weight_payload": 3000 - m_curb,
        "weight_mass_change": m_curb - 2000,
    }


@pytest.fixture(scope="module")
def two_parts(tmp_path_factory):
    """The two-part budget on the F-150, its motor rated 41 kW continuous (for the LibreOffice edit below)."""
    root = tmp_path_factory.mktemp("budget")
    d = _data(TWO_PARTS)
    d["motor"]["continuous_power"] = "41 kW"
    src = write_yaml(root / "two.yaml", d)
    book = root / "two.xlsx"
    res = run("build", src, "-o", book)
    assert res.exit_code == 0, res.output
    return src, book


def test_axle_loads_by_moments_about_the_front_axle():
    # 1000 kg at 1 m behind the front axle of a 2.5 m wheelbase: 400 kg on the rear axle, 600 kg on the front
    front, rear = axle_loads(1000.0, 1000.0 * 1.0, 2.5)
    assert (front, rear) == pytest.approx((600.0, 400.0), rel=1e-15)
    b = mass_budget(1000.0, 0.6, 2.5, [], [], 0.0, 0.0)
    assert b.curb.front_fraction == pytest.approx(0.6, rel=1e-15) and b.vehicle_mass == 1000.0


def test_a_two_part_budget_by_hand(two_parts):
    src, book = two_parts
    hand = _two_parts_by_hand()
    si = load(src).si
    assert si["vehicle_mass"] == pytest.approx(hand["vehicle_mass"], rel=1e-12)
    assert si["vehicle_front_weight_fraction"] == pytest.approx(hand["vehicle_front_weight_fraction"], rel=1e-12)
    cached = named_values(book)
    for name, value in hand.items():
        assert cached[name] == pytest.approx(value, rel=1e-12, abs=1e-9), name
    # the verdicts by hand: laden 2,663.6 kg under 3,000 kg, its front axle 1,259.6 kg under 1,500 kg, its rear
    # axle (3,593.5 + 300 x 3) / 3.2004 = 1,404.0 kg just over 1,400 kg
    for key in ("gvwr", "gawr_front", "gawr_rear"):
        assert cached[f"weight_{key}_status"] == ("PASS" if hand[f"weight_{key}_margin"] >= 0 else "FAIL"), key
    assert [cached[f"weight_{k}_status"] for k in ("gvwr", "gawr_front", "gawr_rear")] == ["PASS", "PASS", "FAIL"]
    # the models drive the budget's mass: eq. 12's total mass on the SteadyState sheet
    assert cached["total_mass"] == pytest.approx(hand["weight_driven_mass"], rel=1e-12)
    # an independent engine recomputes every formula from the constants: cached = engine = Python
    res = run("check", book, "--engine", "xleval")
    assert res.exit_code == 0, res.output


def test_cargo_behind_the_rear_axle_unloads_the_front_and_may_lift_it(tmp_path):
    """With the cargo 1 m behind the rear axle the front axle is heaviest with the occupants alone (not laden,
    not empty); 1,500 kg of it 5 m behind the rear axle lifts the front axle: the balance verdict FAILs."""
    x = L + 1.0
    d = _data({**TWO_PARTS, "cargo_position": f"{x!r} m"})
    book = tmp_path / "behind.xlsx"
    res = run("build", write_yaml(tmp_path / "behind.yaml", d), "-o", book)
    assert res.exit_code == 0, res.output
    hand, cached = _two_parts_by_hand(cargo_position=x), named_values(book)
    assert hand["weight_front_axle_max"] == hand["weight_driven_front_axle"]       # the occupants' state
    for name in ("weight_front_axle_max", "weight_rear_axle_max", "weight_gawr_front_margin", "weight_laden_front_axle"):
        assert cached[name] == pytest.approx(hand[name], rel=1e-12), name
    assert cached["weight_balance_status"] == "PASS"
    d["conversion"].update(cargo_mass="1500 kg", cargo_position=f"{L + 5.0!r} m", gvwr="9000 kg", gawr_rear="9000 kg")
    book = tmp_path / "lifted.xlsx"
    res = run("build", write_yaml(tmp_path / "lifted.yaml", d), "-o", book)
    assert res.exit_code == 0, res.output
    res = run("check", book, "--engine", "xleval")        # an engine through MAX and MIN of a negative load
    assert res.exit_code == 0, res.output
    cached = named_values(book)
    m_laden = 2000 - 250 + 80 + BATTERY + 80 + 1500
    M_laden = 2000 * 0.4 * L - 250 * 0.2 + 80 + BATTERY * 2.0 + 80 * 1.2 + 1500 * (L + 5.0)
    front = m_laden - M_laden / L                                                  # by hand: below zero
    assert front < 0 and cached["weight_laden_front_axle"] == pytest.approx(front, rel=1e-12)
    assert cached["weight_axle_load_min"] == pytest.approx(front, rel=1e-12)
    assert cached["weight_balance_status"] == "FAIL"
    assert [cached[f"weight_{k}_status"] for k in ("gvwr", "gawr_front", "gawr_rear")] == ["PASS"] * 3


@pytest.mark.slow
def test_a_sensitivity_to_the_mass_the_budget_sets_is_live(tmp_path):
    """studies.sensitivity over vehicle.mass, which the budget sets: its steady-state rows are live formulas
    over the Weight sheet's W0, and an independent engine agrees with Python."""
    d = _data(TWO_PARTS)
    d["studies"] = {"sensitivity": {"step": 0.1, "outputs": ["cruise_motor_power"], "inputs": ["vehicle.mass"]}}
    book = tmp_path / "sens.xlsx"
    res = run("build", write_yaml(tmp_path / "sens.yaml", d), "-o", book)
    assert res.exit_code == 0, res.output
    ws = openpyxl.load_workbook(book)["Sensitivity"]
    assert "vehicle.mass" in [ws.cell(r, 1).value for r in range(1, ws.max_row + 1)]
    res = run("check", book, "--engine", "xleval")
    assert res.exit_code == 0, res.output


def test_a_budget_of_the_papers_truck_gives_every_output_within_1e_9():
    """The donor is the paper's W0 at its 55 % front share and the battery sits at the same 45 % of the
    wheelbase: the budget's W0, W_b and c/L are the paper's, and so is every result."""
    budget = {"donor_curb_mass": "4000 lb", "donor_front_axle_share": 0.55, "gvwr": "7000 lb", "gawr_front": "4000 lb",
              "gawr_rear": "4000 lb", "battery_position": f"{0.45 * 126!r} in", "occupant_mass": "0 kg",
              "occupant_position": "1 m", "cargo_mass": "0 kg", "cargo_position": "3 m"}
    paper, converted = (loads(_yaml(d)) for d in (_data(), _data(budget)))
    assert converted.si["vehicle_mass"] == pytest.approx(4000 * LB, rel=1e-12)
    assert converted.si["vehicle_front_weight_fraction"] == pytest.approx(0.55, rel=1e-12)
    a, b = compute_models(paper), compute_models(converted)
    compared = 0
    for name, value in a.results.items():
        if isinstance(value, float) and math.isfinite(value):
            assert b.results[name] == pytest.approx(value, rel=1e-9, abs=1e-12), name
            compared += 1
    for name, value in a.derived.to_dict().items():
        if isinstance(value, float) and math.isfinite(value):
            assert b.derived.to_dict()[name] == pytest.approx(value, rel=1e-9, abs=1e-12), name
            compared += 1
    for field in ("time_to_60", "peak_motor_power", "peak_battery_power", "traction_limited_share"):
        assert getattr(b.dynamic.run, field) == pytest.approx(getattr(a.dynamic.run, field), rel=1e-9, abs=1e-12)
    for ra, rb in zip(a.cycles.rows, b.cycles.rows):
        assert rb.result.battery_energy == pytest.approx(ra.result.battery_energy, rel=1e-9)
    assert compared > 40


def _yaml(d):
    import yaml

    return yaml.safe_dump(d, sort_keys=False)


def test_the_loader_returns_what_was_typed_and_the_pipeline_derives_w0_and_c_over_l():
    """The loader leaves out what the budget sets; the model pipeline's first step derives it, by hand
    (W0 = donor - removed + added + occupant + cargo - battery, c/L = the front axle's share of the moments),
    and an impossible budget loads but stops the pipeline with the loader's one line naming the key."""
    from evbook.errors import InputError
    from evbook.model.derived_inputs import derive_inputs

    text = _yaml(_data(TWO_PARTS))
    typed = loader.loads(text, source="two.yaml")
    assert "vehicle_mass" not in typed.si and "vehicle_front_weight_fraction" not in typed.si
    assert typed.derived_items == {} and typed.derived_names == ("vehicle_mass", "vehicle_front_weight_fraction")
    derived = derive_inputs(typed).si
    # driven state: donor - removed + added + occupant + battery (the cargo only laden); W0 leaves out W_b
    m = 2000 - 250 + 80 + 80 + BATTERY
    assert derived["vehicle_mass"] == pytest.approx(m - BATTERY, rel=1e-12)
    moment = 2000 * 0.4 * L - 250 * 0.2 + 80 * 1.0 + 80 * 1.2 + BATTERY * 2     # the donor at (1 - 0.6) L
    assert derived["vehicle_front_weight_fraction"] == pytest.approx(1 - moment / (m * L), rel=1e-12)
    assert derive_inputs(typed).si == derived                   # the same values each call
    bad = _data({**TWO_PARTS, "battery_position": "15 m", "donor_curb_mass": "100 kg"})
    inp = loader.loads(_yaml(bad), source="bad.yaml")          # typed values in range: the loader takes it
    with pytest.raises(InputError) as exc:
        derive_inputs(inp)
    assert exc.value.where == "conversion.battery_position" and "outside the wheelbase" in exc.value.message
    assert exc.value.line == inp.items["conversion_battery_position"].line


def test_moving_a_part_rearward_speeds_a_traction_limited_rear_drive_truck_as_eq_18_predicts():
    """On a slippery road (mu = 0.45) the rear tyres limit the 0-60 run; moving the battery 1 m rearward puts
    more static weight on them (c/L falls), so the run is faster, by what the independent integration in time
    gives for the two weight splits computed by hand."""
    times, oracle, fractions = [], [], []
    for x_b in (1.2, 2.2):
        budget = {**TWO_PARTS, "battery_position": f"{x_b} m", "cargo_mass": "0 kg"}
        inp = loads(_yaml(_data(budget)))
        inp.si  # noqa: B018 -- validated
        m = 2000 - 250 + 80 + BATTERY + 80
        moment = 2000 * 0.4 * L - 250 * 0.2 + 80 * 1.0 + BATTERY * x_b + 80 * 1.2
        by_hand = 1 - moment / (m * L)
        si = dict(inp.si, environment_road_friction_coefficient=0.45)
        assert si["vehicle_front_weight_fraction"] == pytest.approx(by_hand, rel=1e-12)
        fractions.append(by_hand)
        d = _data(budget)
        d["environment"]["road_friction_coefficient"] = 0.45
        run_ = compute_models(loads(_yaml(d))).dynamic.run
        assert run_.traction_limited_share > 0.1                 # the tyres limit the run
        times.append(run_.time_to_60)
        oracle.append(simulate_zero_to_sixty(si, inp.motor, rtol=1e-10, atol=1e-10).time_to_60)
    assert fractions[1] < fractions[0]
    assert times[1] < times[0]                                   # more weight on the driven rear axle: faster
    np.testing.assert_allclose(times, oracle, rtol=1e-6)         # quadrature in speed vs integration in time
    assert (times[1] - times[0]) == pytest.approx(oracle[1] - oracle[0], rel=1e-3)


@pytest.mark.slow
def test_the_weight_sheet_reads_back_and_exports_its_parts(two_parts, tmp_path):
    src, book = two_parts
    back, typed = read_inputs(book), load(src)
    assert back.si == typed.si
    assert [(p.item, p.source) for p in back.budget.parts] == [("Engine", "scale ticket"), ("Motor", None)]
    exported = tmp_path / "back.yaml"
    assert run("export", book, "-o", exported).exit_code == 0
    again = load(exported)
    assert again.si == typed.si and again.budget.parts == typed.budget.parts
    # a part renamed in the workbook is an input edit that check names; a number typed as its name is its text
    wb = openpyxl.load_workbook(book)
    sheet, col, row, _ = name_ref(open_workbook(book), "conversion_added_1_item")
    wb[sheet][f"{col}{row}"] = "Motor and adapter"
    sheet, col, row, _ = name_ref(open_workbook(book), "conversion_removed_1_item")
    wb[sheet][f"{col}{row}"] = 42
    sheet, col, row, _ = name_ref(open_workbook(book), "evbook_name")        # every text input reads so
    wb[sheet][f"{col}{row}"] = 2021
    edited = tmp_path / "renamed.xlsx"
    wb.save(edited)
    res = run("check", edited)
    assert "conversion.added[0].item" in res.output and "conversion.removed[0].item" in res.output, res.output
    back = read_inputs(edited)
    assert [p.item for p in back.budget.parts] == ["42", "Motor and adapter"] and back.name == "2021"


def test_the_summary_shows_the_axle_loads_against_the_ratings(two_parts):
    """The Summary's weight rows, in kg (the donor typed in kg): the rating, the load by hand, the verdict."""
    _, book = two_parts
    hand = _two_parts_by_hand()
    ws = openpyxl.load_workbook(book, data_only=True)["Summary"]
    rows = {ws.cell(r, 1).value: [ws.cell(r, c).value for c in range(2, 7)] for r in range(1, ws.max_row + 1)}
    for label, rating, heaviest, verdict in (
            ("Front axle load, its heaviest state (GAWR)", 1500, hand["weight_front_axle_max"], "PASS"),
            ("Rear axle load, its heaviest state (GAWR)", 1400, hand["weight_rear_axle_max"], "FAIL"),
            ("Laden mass, occupants and cargo (GVWR)", 3000, hand["weight_laden_mass"], "PASS")):
        got = rows[label]
        assert got[0] == pytest.approx(rating, rel=1e-12) and got[1] == "kg" and got[3] == "kg", label
        assert got[2] == pytest.approx(heaviest, rel=1e-12) and got[4] == verdict, label
    balance = rows["Lightest axle load: both axles carry load in every state"]
    assert hand["weight_axle_load_min"] > 0 and balance[2] == pytest.approx(hand["weight_axle_load_min"], rel=1e-12)
    assert balance[0] is None and balance[4] == "PASS"
    payload = rows["Payload, GVWR - curb mass (donor, converted)"]
    assert payload[0] == pytest.approx(1000, rel=1e-12) and payload[2] == pytest.approx(hand["weight_payload"], rel=1e-12)


@pytest.mark.parametrize("change, key, words", [
    (lambda d: d["vehicle"].update(mass="4000 lb"), "vehicle.mass", "not both"),
    (lambda d: d["conversion"]["removed"][0].pop("item"), "conversion.removed[0].item", "missing required key"),
    (lambda d: d["conversion"]["removed"][0].update(weight="1 kg"), "conversion.removed[0].weight", "unknown key"),
    (lambda d: d["conversion"]["removed"].append({"item": "Everything", "mass": "3000 kg", "position": "1 m"}),
     "conversion.removed", "must be positive"),
    (lambda d: d["conversion"].update(battery_position="15 m", donor_curb_mass="100 kg"),
     "conversion.battery_position", "outside the wheelbase"),
    (lambda d: d["conversion"].update(gvwr="3000"), "conversion.gvwr", "unit"),
])
def test_a_bad_budget_is_one_line_naming_the_key_and_nothing_is_written(tmp_path, change, key, words):
    d = _data(TWO_PARTS)
    change(d)
    src = write_yaml(tmp_path / "bad.yaml", d)
    out = tmp_path / "bad.xlsx"
    out.write_bytes(b"the engineer's previous workbook")
    res = run("build", src, "-o", out, "--force")
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and key in lines[0] and words in lines[0] and "Traceback" not in res.output, res.output
    assert out.read_bytes() == b"the engineer's previous workbook"


@pytest.fixture(scope="module")
def lo_edit(two_parts, tmp_path_factory):
    """The two-part workbook with the engine's mass typed as 300 kg and the motor's continuous power as 60 kW in
    LibreOffice (over UNO), recalculated, saved."""
    from _uno import start_uno_office

    _, book = two_parts
    wb = open_workbook(book)
    typed = []
    for name, value in (("conversion_removed_1_mass", 300), ("motor_continuous_power", 60)):
        sheet, _, row, _ = name_ref(wb, name)
        typed.append((sheet, f"C{row}", value))
    office = start_uno_office()
    try:
        return office.save_as(book, tmp_path_factory.mktemp("budget-lo") / "edited.xlsx", typed)
    finally:
        office.close()


@pytest.mark.libreoffice
def test_a_libreoffice_edit_of_a_parts_mass_moves_the_live_results_and_check_names_it(lo_edit):
    saved = named_values(lo_edit)                    # what LibreOffice computed and saved
    d = copy.deepcopy(TWO_PARTS)
    d["removed"][0]["mass"] = "300 kg"
    m_curb = 2000 - 300 + 80 + BATTERY
    M_curb = 2000 * 0.4 * L - 300 * 0.2 + 80 * 1.0 + BATTERY * 2.0
    assert saved["weight_curb_mass"] == pytest.approx(m_curb, rel=1e-9)              # by hand
    assert saved["weight_curb_rear_axle"] == pytest.approx(M_curb / L, rel=1e-9)
    assert saved["vehicle_mass"] == pytest.approx(m_curb + 80 - BATTERY, rel=1e-9)
    python = compute_models(loads(_yaml(_data(d)))).results                          # the Python model
    assert saved["total_mass"] == pytest.approx(python["total_mass"], rel=1e-9)
    assert saved["cruise_motor_power"] == pytest.approx(python["cruise_motor_power"], rel=1e-9)
    assert saved["dynamic_results_stale"] is True                                    # the 0-60 run is stale, live
    # the continuous rating is live too: 60 kW against the cruise demand LibreOffice computed with the new mass
    demand = python["cruise_motor_power"]                                            # kW, above the 41 kW built
    assert 41 < demand < 60 and saved["motor_continuous_power"] == pytest.approx(60e3, rel=1e-12)
    assert saved["req_margin_continuous_cruise_power"] == pytest.approx(60 - demand, rel=1e-9)
    assert saved["req_status_continuous_cruise_power"] == "PASS"                     # FAIL as built
    res = run("check", lo_edit)
    assert res.exit_code == 1, res.output
    assert "conversion.removed[0].mass  250 kg → 300 kg" in res.output and "stale" in res.output, res.output
    assert re.search(r"motor\.continuous_power +41 kW → 60 kW", res.output), res.output
    assert "zero_to_sixty_time" in res.output and "problem" not in res.output


def test_the_built_rating_fails_the_cruise_before_the_edit(two_parts):
    assert named_values(two_parts[1])["req_status_continuous_cruise_power"] == "FAIL"     # 41 kW below ~52 kW
