"""The LiveRun sheet: the full-throttle run as live formulas over speed cells (paper eqs. 17-23).

Expected values come from closed forms worked out here (t = m V / F under a constant force, t = m (V2^2 - V1^2)
/ 2P under a pure power limit, a traction-limited start then the power limit) and from the Python model of
record (adaptive Gauss-Kronrod, :func:`evbook.physics.powertrain.acceleration_runs`), never from the table
itself. The formulas are evaluated by xleval here (and by the formulas engine where marked); LibreOffice and
Gnumeric are in tests/test_live_run_engines.py.
"""

from __future__ import annotations

import math
import re

import pytest

from evbook.io.loader import load
from evbook.model import live_run as lr
from evbook.model.pipeline import compute_models
from evbook.verify.cells import book_cells, recompute_formulas
from evbook.workbook.writer import render
from vehicles import ROOT, VEHICLES, variant, write_yaml

SIXTY = 26.8224
#: the closed forms' vehicle: no lift or grade, drag and rolling resistance coefficients 1e-9 (they must be
#: positive: a change below 1e-8 relative in every time); a datasheet motor of constant torque over the run (base
#: speed above 60 mph at the gear), efficiency 1, no gear loss (eq. 21 lossless)
BARE = dict(vehicle__drag_coefficient=1e-9, vehicle__lift_coefficient=0.0,
            vehicle__rolling_resistance_coefficient=1e-9,
            environment__grade="0 deg", cycles=None, studies=None, requirements__range_cycle=None)


def _datasheet(torque, power="400 kW"):
    return {"description": "closed-form motor", "peak_torque": torque, "peak_power": power,
            "max_speed": "15000 rpm", "efficiency": 1.0}


def _cell(names, name):
    m = re.match(r"^'(.+)'!\$([A-Z]+)\$(\d+)$", names[name])
    return m.group(1), m.group(2) + m.group(3)


def _book(tmp_path, data, key="v"):
    """(inputs, models, the rendered cells) of the vehicle ``data``."""
    inputs = load(write_yaml(tmp_path / f"{key}.yaml", data))
    models = compute_models(inputs)
    return inputs, models, book_cells(render(inputs, models, package=False, layout=False)[1])


def _xleval(cells, edits=()) -> dict:
    """xleval's value of every single-cell name, after replacing the SI value of each edited input name."""
    for name, si in dict(edits).items():
        key = _cell(cells.names, name)
        cells.formulas.pop(key, None)
        cells.values[key] = si
    values = recompute_formulas(cells)
    out = {}
    for name, ref in cells.names.items():
        if ":" not in ref:
            key = _cell(cells.names, name)
            out[name] = values.get(key, cells.values.get(key))
    return out


def _mass_speed(si):
    m = si["vehicle_mass"] + si["battery_mass"]
    return m, si["drivetrain_gear_ratio"], si["vehicle_wheel_radius"]


def test_constant_force_gives_t_equal_m_v_over_f(tmp_path):
    """Constant torque through the gear, no road load and no limit reached: a = F / m at every speed, the midpoint
    rule is exact and t = m V / F (eq. 17 with eq. 21)."""
    data = variant(**BARE, motor=_datasheet("300 N*m"), battery__max_power="5000 kW")
    inputs, _, cells = _book(tmp_path, data)
    m, G, r = _mass_speed(inputs.si)
    force = G * 300.0 / r
    v = _xleval(cells)
    assert v["zero_to_sixty_live"] == pytest.approx(m * SIXTY / force, rel=1e-8)
    assert v["zero_to_sixty_live_distance"] == pytest.approx(m * SIXTY**2 / (2 * force), rel=1e-8)
    assert v["zero_to_sixty_live_status"] == "PASS"


def test_pure_power_limit_gives_t_equal_m_dv2_over_2p(tmp_path):
    """Above the speed where the battery's power P = F_t V meets the tyres' limit, F = P / V (eta 1): a = P / (m V),
    1/a linear in V and t = m (V2^2 - V1^2) / 2P from 20 to 60 mph; each end's part cell is off by at most
    dV^2 m / 8P (the cell's a taken at its middle, not at the part's)."""
    target = {"from": "20 mph", "to": "60 mph", "within": "10 s"}
    data = variant(**BARE, motor=_datasheet("1000 N*m", "800 kW"), battery__max_power="100 kW",
                   requirements__acceleration=[target])
    inputs, _, cells = _book(tmp_path, data)
    m = _mass_speed(inputs.si)[0]
    P, v1 = 100e3, 20 * 0.44704
    v = _xleval(cells)
    expected = m * (SIXTY**2 - v1**2) / (2 * P)
    assert v["live_acceleration_20mph_60mph_time"] == pytest.approx(expected, abs=2 * lr.STEP**2 * m / (8 * P))
    assert abs(v["live_acceleration_20mph_60mph_time"] - expected) > 1e-9      # the part cells are not exact


def test_a_traction_limited_start_then_the_power_limit(tmp_path):
    """The tyres' limit of eq. 23 without aerodynamics, F_t = mu W b / (L - mu h), up to V1 = P / F_t, then the
    battery's power: t = m V1 / F_t + m (V^2 - V1^2) / 2P. The cell holding V1 is first-order: within
    dV^2 m / 8P."""
    data = variant(**BARE, motor=_datasheet("1000 N*m", "800 kW"), battery__max_power="100 kW")
    inputs, models, cells = _book(tmp_path, data)
    si = inputs.si
    m = _mass_speed(si)[0]
    mu, L, h = si["environment_road_friction_coefficient"], si["vehicle_wheelbase"], si["vehicle_cg_height"]
    b = L * (1 - si["vehicle_front_weight_fraction"])
    f_t = mu * m * si["environment_gravity"] * b / (L - mu * h)
    P = 100e3
    v1 = P / f_t
    expected = m * v1 / f_t + m * (SIXTY**2 - v1**2) / (2 * P)
    v = _xleval(cells)
    assert v["zero_to_sixty_live"] == pytest.approx(expected, abs=lr.STEP**2 * m / (8 * P))
    assert models.dynamic.run.time_to_60 == pytest.approx(expected, rel=1e-8)      # the model of record: exact
    assert v["live_run_agrees"] is True


def _python(models, live_name):
    """The model of record's value of a live result (by the name pairs of model.live_run)."""
    pairs = {lv: (pn, pv, tol) for lv, _, pn, pv, tol in
             lr.python_pairs(models.live_run, models.dynamic, models.acceleration, models.derived)}
    return pairs[live_name]


TEMPLATES = sorted(p.stem for p in (ROOT / "templates").glob("*.yaml"))


@pytest.mark.parametrize("stem", TEMPLATES)
def test_every_template_live_within_the_tolerance_of_python(stem, tmp_path):
    """Every template: xleval's live 0-60 mph time, distance, each acceleration target, the top speed and both
    gradeabilities within the stated tolerance of the Python model of record; the workbook's own cross-check TRUE."""
    inputs = load(ROOT / "templates" / f"{stem}.yaml")
    models = compute_models(inputs)
    cells = book_cells(render(inputs, models, package=False, layout=False)[1])
    v = _xleval(cells)
    held = [n for n in v if lr.python_name_of(n)]
    assert "zero_to_sixty_live" in held and len(held) == 5 + len(models.live_run.targets)
    assert {"top_speed_live", "max_grade_at_speed_live", "max_start_grade_live"} <= set(held)
    for name in held:
        _, python, tol = _python(models, name)
        assert lr.agrees(v[name], python, tol), (name, v[name], python)
        if isinstance(python, float):
            assert v[name] == pytest.approx(python, abs=tol)
    assert v["live_run_agrees"] is True


@pytest.mark.parametrize("key", [k for k in VEHICLES if k != "f150"])
def test_every_test_vehicle_live_within_the_tolerance_of_python(key, built_books):
    """The test vehicles (SI units with a mass budget, a rated van on a 3 deg grade, ...): the cached live values
    (which xleval reproduces: tests/test_one_model.py checks every cached value) within the tolerance of Python."""
    from _xlsx import named_values

    v = named_values(built_books[key][1])
    assert isinstance(v["zero_to_sixty_live"], float) and isinstance(v["top_speed_live"], float)
    for name in [n for n in v if lr.python_name_of(n)]:
        python_name, tol, reached = lr.python_name_of(name)
        python = v[python_name] if isinstance(v[reached], float) else "not reached"
        assert lr.agrees(v[name], python, tol), (name, v[name], python)
    assert v["live_run_agrees"] is True


def test_the_table_runs_to_the_highest_target_speed_at_the_stated_step(tmp_path):
    """Equal cells of 0.6 mph from 0 (100 to 60 mph), as many as reach the highest target speed: 120 km/h for the
    Ioniq 5 (its passing target), 60 mph for the F-150."""
    ioniq = compute_models(load(ROOT / "templates" / "ioniq5_awd.yaml")).live_run
    assert lr.STEP == pytest.approx(0.6 * 0.44704, rel=1e-15)
    assert ioniq.rows == math.ceil(120 / 3.6 / lr.STEP) and ioniq.top >= 120 / 3.6
    assert compute_models(load(ROOT / "templates" / "f150.yaml")).live_run.rows == 100


def test_edits_move_the_live_run_to_a_build_of_the_edited_yaml(tmp_path):
    """Battery mass, gear ratio and peak torque edited in the workbook (xleval): the live 0-60 mph time moves to
    within the tolerance of the model of record built from a YAML with those values; with the requirement set
    between the two times the live verdict flips from PASS to FAIL while the Python one only goes STALE."""
    base_data = variant(cycles=None, studies=None, requirements__range_cycle=None)
    inputs, models, cells = _book(tmp_path, base_data, "base")
    before = models.dynamic.run.time_to_60
    edited = variant(cycles=None, studies=None, requirements__range_cycle=None, battery__mass="1500 lb",
                     drivetrain__gear_ratio=8.5)
    edited["motor"]["curve"] = [[s, t * 0.9, e] for s, t, e in edited["motor"]["curve"]]
    edited_models = compute_models(load(write_yaml(tmp_path / "edited.yaml", edited)))
    after = edited_models.dynamic.run.time_to_60
    assert after > before + 0.5
    between = {"requirements_zero_to_sixty": 0.5 * (before + after)}
    v = _xleval(_book(tmp_path, base_data, "again")[2], between)
    assert v["zero_to_sixty_live_status"] == "PASS" and v["zero_to_sixty_live"] == pytest.approx(before, abs=1e-3)
    edits = {"battery_mass": 1500 * 0.45359237, "drivetrain_gear_ratio": 8.5, **between}
    names = cells.names
    sheet, col, first, last = re.match(r"^'(.+)'!\$([A-Z]+)\$(\d+):\$[A-Z]+\$(\d+)$", names["motor_torque"]).groups()
    for r in range(int(first), int(last) + 1):          # the SI torque column: 0.9 of each row
        key = (sheet, f"{col}{r}")
        edits_cell = float(cells.values[key]) * 0.9
        cells.formulas.pop(key, None)
        cells.values[key] = edits_cell
    v = _xleval(cells, edits)
    assert v["zero_to_sixty_live"] == pytest.approx(after, abs=lr.TOLERANCE)
    d, base = edited_models.derived.to_dict(), models.derived.to_dict()
    for name, factor in (("top_speed", 3.6), ("max_grade_at_speed", 1.0), ("max_start_grade", 1.0)):
        tol = lr.LIMIT_TOLERANCES[name]
        assert abs(d[name] - base[name]) * factor > 10 * tol, name          # the edits move it
        assert v[f"{name}_live"] == pytest.approx(d[name] * factor, abs=tol), name
    assert v["zero_to_sixty_live_status"] == "FAIL" and v["live_run_agrees"] == "n/a: Python stale"
    assert v["dynamic_results_stale"] is True and v["zero_to_sixty_status"] == "STALE"


@pytest.mark.slow
def test_check_holds_the_live_run_against_python_on_the_edited_inputs(template_book):
    """``evbook check`` after an edit of the battery mass: the Python results are stale, the live ones are
    recomputed and held against a fresh Python run on the edited inputs (a note, no problem)."""
    import openpyxl

    from evbook.verify.check import check_workbook
    from evbook.workbook.addresses import INPUTS, letter

    wb = openpyxl.load_workbook(template_book)
    sheet, _ = _cell({n: d.attr_text for n, d in wb.defined_names.items()}, "battery_mass")
    row = int(re.search(r"\$(\d+)$", wb.defined_names["battery_mass"].attr_text).group(1))
    wb[sheet][f"{letter(INPUTS.value)}{row}"].value = 1500
    wb.save(template_book)
    report = check_workbook(template_book)
    assert report.stale is not None and not report.findings, report.text()
    expected = compute_models(load(write_yaml(template_book.with_suffix(".yaml"), variant(battery__mass="1500 lb"))))
    note = next(n for n in report.notes if n.startswith("live run:"))
    live = float(re.search(r"zero_to_sixty_live ([0-9.]+) s", note).group(1))
    assert live == pytest.approx(expected.dynamic.run.time_to_60, abs=lr.TOLERANCE)


def test_review_of_an_edited_workbook_shows_the_new_live_time(template_books, tmp_path):
    """``evbook review`` of the F-150 workbook with its battery mass typed from 1000 lb to 1500 lb (openpyxl: no
    cached values, every formula recomputed) against its build: the live 0-60 mph time is a changed headline
    output, moved to a fresh Python run's time on the edited inputs within the tolerance."""
    import shutil

    import openpyxl

    from evbook.verify.review import review
    from evbook.verify.values import values_of
    from evbook.workbook.addresses import INPUTS, letter

    book = tmp_path / "edited.xlsx"
    shutil.copyfile(template_books["f150"], book)
    wb = openpyxl.load_workbook(book)
    sheet, _ = _cell({n: d.attr_text for n, d in wb.defined_names.items()}, "battery_mass")
    row = int(re.search(r"\$(\d+)$", wb.defined_names["battery_mass"].attr_text).group(1))
    wb[sheet][f"{letter(INPUTS.value)}{row}"].value = 1500
    wb.save(book)
    r = review(values_of(template_books["f150"]), values_of(book))
    change = next(c for c in r.headline if c.name == "zero_to_sixty_live")
    expected = compute_models(load(write_yaml(tmp_path / "v.yaml", variant(battery__mass="1500 lb"))))
    base = compute_models(load(write_yaml(tmp_path / "b.yaml", variant()))).dynamic.run.time_to_60
    assert change.old.value.value == pytest.approx(base, abs=lr.TOLERANCE)
    assert change.new.value.value == pytest.approx(expected.dynamic.run.time_to_60, abs=lr.TOLERANCE)


@pytest.mark.parametrize("changes,words", [
    (dict(vehicle__top_speed_limit="80 km/h"), lr.NOT_REACHED_LIMITER),
    (dict(environment__grade="25 deg"), lr.NOT_REACHED_STALLS)], ids=["limiter", "stalls"])
def test_a_target_not_reached_reads_so_in_both_models(changes, words, tmp_path):
    """A speed limiter below 60 mph, a grade too steep to reach it: the live time says why in words (xleval),
    the Python model says not reached too, and the two agree (neither is a number)."""
    inputs, models, cells = _book(tmp_path, variant(cycles=None, requirements__range_cycle=None, **changes))
    v = _xleval(cells)
    assert v["zero_to_sixty_live"] == words and v["zero_to_sixty_live_status"] == "FAIL"
    assert not models.dynamic.run.reached
    assert v["live_run_agrees"] is True


def test_the_formulas_engine_gives_the_traction_limited_start_too(tmp_path):
    """The closed form of the traction-limited start (see above), recomputed by the formulas package from the
    written file: the same live time as xleval and within dV^2 m / 8P of the closed form."""
    from evbook.verify.engines import FormulasModel, defined_names
    from evbook.workbook.build import build_workbook

    data = variant(**BARE, motor=_datasheet("1000 N*m", "800 kW"), battery__max_power="100 kW")
    book = tmp_path / "v.xlsx"
    build_workbook(write_yaml(tmp_path / "v.yaml", data), book)
    names = defined_names(book)
    # the two results and their precedents (the LiveRun sheet); the whole workbook: tests/test_crosscheck.py
    values = FormulasModel(book, outputs=[names[n] for n in ("zero_to_sixty_live", "live_run_agrees")]).calculate()
    got = {n: values[names[n]] for n in ("zero_to_sixty_live", "live_run_agrees")}
    inputs, _, cells = _book(tmp_path, data, "again")
    si = inputs.si
    m = _mass_speed(si)[0]
    mu, L, h = si["environment_road_friction_coefficient"], si["vehicle_wheelbase"], si["vehicle_cg_height"]
    f_t = mu * m * si["environment_gravity"] * L * (1 - si["vehicle_front_weight_fraction"]) / (L - mu * h)
    P = 100e3
    v1 = P / f_t
    assert got["zero_to_sixty_live"] == pytest.approx(m * v1 / f_t + m * (SIXTY**2 - v1**2) / (2 * P),
                                                      abs=lr.STEP**2 * m / (8 * P))
    assert got["zero_to_sixty_live"] == pytest.approx(_xleval(cells)["zero_to_sixty_live"], rel=1e-12)
    assert got["live_run_agrees"] is True


def _geometry(si):
    mu, L, h = si["environment_road_friction_coefficient"], si["vehicle_wheelbase"], si["vehicle_cg_height"]
    return mu, L, h, L * (1 - si["vehicle_front_weight_fraction"])


def test_top_speed_where_a_constant_force_meets_the_road_load(tmp_path):
    """Constant torque through the gear to beyond the top speed (no battery or tyre limit), no lift or grade: the
    top speed solves G T / r = R_x + C V^2 (eqs. 2, 3, 17 with a = 0): V = sqrt((G T / r - R_x) / C)."""
    data = variant(cycles=None, studies=None, requirements__range_cycle=None, vehicle__lift_coefficient=0.0,
                   environment__grade="0 deg", battery__max_power="5000 kW",
                   motor=dict(_datasheet("100 N*m", "300 kW"), max_speed="30000 rpm"))
    inputs, models, cells = _book(tmp_path, data)
    si = inputs.si
    m, G, r = _mass_speed(si)
    C = 0.5 * si["environment_air_density"] * si["vehicle_drag_coefficient"] * si["vehicle_frontal_area"]
    R = si["vehicle_rolling_resistance_coefficient"] * m * si["environment_gravity"]
    expected = math.sqrt((G * 100.0 / r - R) / C)
    assert expected < 300e3 / 100.0 * r / G                           # below the motor's base speed
    v = _xleval(cells)
    tol = lr.LIMIT_TOLERANCES["top_speed"]
    assert v["top_speed_live"] == pytest.approx(expected * 3.6, abs=tol)
    assert models.derived.top_speed.speed * 3.6 == pytest.approx(expected * 3.6, abs=1e-9)
    assert v["top_speed_live_status"] == ("PASS" if expected >= si["requirements_cruise_speed"] else "FAIL")


def test_gradeability_under_a_constant_force_and_at_the_tyres_limit(tmp_path):
    """A constant force F (torque through the gear, no drag, battery or tyre limit): F - R_x = W sin(theta) at any
    speed, slope 100 tan(asin((F - R_x) / W)); a rear-driven start at its tyres' limit (eq. 23 at V = 0, D_A = 0,
    R_x ~ 0): mu W b cos(theta) / (L - mu h) = W sin(theta), slope 100 mu b / (L - mu h)."""
    gentle = variant(**BARE, motor=_datasheet("100 N*m", "150 kW"), battery__max_power="5000 kW")
    inputs, _, cells = _book(tmp_path, gentle, "gentle")
    si = inputs.si
    m, G, r = _mass_speed(si)
    W, R = m * si["environment_gravity"], 1e-9 * m * si["environment_gravity"]
    slope = 100 * math.tan(math.asin((G * 100.0 / r - R) / W))
    v = _xleval(cells)
    tol = lr.LIMIT_TOLERANCES["max_grade_at_speed"]
    assert v["max_grade_at_speed_live"] == pytest.approx(slope, abs=tol)
    assert v["max_start_grade_live"] == pytest.approx(slope, abs=tol)
    steep = variant(**BARE, motor=_datasheet("1000 N*m", "800 kW"), battery__max_power="100 kW")
    inputs, models, cells = _book(tmp_path, steep, "steep")
    mu, L, h, b = _geometry(inputs.si)
    v = _xleval(cells)
    assert models.derived.gradeability.start.limited_by == "traction"
    assert v["max_start_grade_live"] == pytest.approx(100 * mu * b / (L - mu * h), abs=tol)
    assert v["live_run_agrees"] is True
