"""Measured road load in every part of the model (issue 14): inputs, steady state, workbook, 0-60, derived.

Expected values come from hand calculations with the EPA figures, from the
paper's own terms (a vehicle whose coastdown coefficients are A = f_r m g,
B = 0, C = 1/2 rho C_D A at m_test = m must give every output of the
coefficient-free build), and from an independent quadrature of the 0-60 run
written here.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import openpyxl
import pytest
import yaml
from click.testing import CliRunner

from _lo import require_libreoffice
from _xlsx import xleval_values
from evbook.cli import main
from evbook.io import loader
import _time_oracle as dynamics
from evbook.physics import derive
from evbook.verify.compare import differs
from evbook.verify.engines import (FormulasModel, cached_values, defined_names,
                                   recalculate_libreoffice)
from evbook.workbook.build import build_workbook
from vehicles import ROOT, variant, write_yaml
from evbook.model.vehicle_parameters import vehicle_of
from evbook.model.vehicle_parameters import requirements_of
from evbook.model.steady_state import compute as steady_figures
from evbook.model.steady_state import steady_state
from evbook.model.input_names import motor_ratings

N_PER_LBF = 4.4482216152605
MPS_PER_MPH = 0.44704
KG_PER_LB = 0.45359237
EPA = ROOT / "templates" / "f150-epa.yaml"
EPA_BLOCK = {"a": "25.99 lbf", "b": "0.2282 lbf/mph", "c": "0.03257 lbf/mph^2", "test_mass": "5000 lb"}


def measured(**road_load):
    """The paper's F-150 with a measured road load instead of C_D and f_r."""
    return variant(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
                   vehicle__road_load=dict(EPA_BLOCK, **road_load))


def _load(tmp_path, data, name="v.yaml"):
    return loader.load(write_yaml(tmp_path / name, data))


# --- inputs ------------------------------------------------------------------------------------------
def test_epa_template_in_si_by_hand():
    si = loader.load(EPA).si
    assert si["vehicle_road_load_a"] == pytest.approx(25.99 * N_PER_LBF, rel=1e-14)
    assert si["vehicle_road_load_b"] == pytest.approx(0.2282 * N_PER_LBF / MPS_PER_MPH, rel=1e-14)
    assert si["vehicle_road_load_c"] == pytest.approx(0.03257 * N_PER_LBF / MPS_PER_MPH**2, rel=1e-14)
    assert si["vehicle_road_load_test_mass"] == pytest.approx(5000 * KG_PER_LB, rel=1e-14)
    assert "vehicle_drag_coefficient" not in si and "vehicle_rolling_resistance_coefficient" not in si


@pytest.mark.parametrize("key,text,si", [
    ("a", "115.6 N", 115.6),
    ("a", "0.1156 kN", 115.6),
    ("b", "2.27 N/(m/s)", 2.27),
    ("b", "8.172 N/(km/h)", 8.172 * 3.6),
    ("b", "2.27 N*s/m", 2.27),
    ("c", "0.05594 N/(km/h)^2", 0.05594 * 3.6**2),
    ("c", "0.725 kg/m", 0.725),
    ("test_mass", "2268 kg", 2268.0),
])
def test_road_load_units_through_pint(tmp_path, key, text, si):
    got = _load(tmp_path, measured(**{key: text})).si[f"vehicle_road_load_{key}"]
    assert got == pytest.approx(si, rel=1e-12)


def test_negative_b_accepted_while_the_fit_stays_positive(tmp_path):
    # Hyundai Kona Electric in the EPA 2022 list: B = -0.20036 lbf/mph, B^2 < 4 A C
    inp = _load(tmp_path, measured(a="24.859 lbf", b="-0.20036 lbf/mph", c="0.023656 lbf/mph^2"))
    assert inp.si["vehicle_road_load_b"] < 0


BAD = [
    (dict(vehicle__road_load=EPA_BLOCK), "vehicle.drag_coefficient", "not both"),
    (dict(vehicle__drag_coefficient=None), "vehicle.drag_coefficient", "missing required key (or give vehicle.road_load"),
    (dict(vehicle__rolling_resistance_coefficient=None), "vehicle.rolling_resistance_coefficient",
     "missing required key"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load=dict(EPA_BLOCK, b="0.2282 lbf")), "vehicle.road_load.b",
     "unit 'lbf' is a force, not a force per speed"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load=dict(EPA_BLOCK, c="0.03 lbf/mph")), "vehicle.road_load.c",
     "is a force per speed, not a force per speed squared"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load=dict(EPA_BLOCK, a="-25.99 lbf")), "vehicle.road_load.a", "must be positive"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load=dict(EPA_BLOCK, c="-0.03 lbf/mph^2")), "vehicle.road_load.c", "must be positive"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load=dict(EPA_BLOCK, b="-3 lbf/mph")), "vehicle.road_load.b", "negative near"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load={k: v for k, v in EPA_BLOCK.items() if k != "test_mass"}),
     "vehicle.road_load.test_mass", "missing required key"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load=dict(EPA_BLOCK, d="1 lbf/mph^3")), "vehicle.road_load.d", "unknown key"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
          vehicle__road_load="25.99 lbf"), "vehicle.road_load", "must be a mapping"),
    (dict(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None, vehicle__frontal_area=None,
          vehicle__road_load=EPA_BLOCK), "vehicle.frontal_area", "lift of eq. 19"),
]


@pytest.mark.parametrize("changes,where,words", BAD, ids=[f"{b[1]}-{i}" for i, b in enumerate(BAD)])
def test_bad_road_load_is_one_line_exit_2_no_workbook(tmp_path, changes, where, words):
    y = write_yaml(tmp_path / "bad.yaml", variant(**changes))
    out = tmp_path / "bad.xlsx"
    res = CliRunner().invoke(main, ["build", str(y), "-o", str(out)])
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output
    assert f"{where}:" in lines[0] and words in lines[0], lines[0]
    assert not out.exists()


# --- steady state ------------------------------------------------------------------------------------
def test_f150_epa_cruise_power_by_hand():
    r = steady_state(loader.load(EPA).si)
    # (25.99 + 0.2282*80 + 0.03257*80^2) lbf x 80 mph; the vehicle with battery is 5000 lb = the test mass
    force_lbf = 25.99 + 0.2282 * 80 + 0.03257 * 80**2
    hand_kw = force_lbf * N_PER_LBF * 80 * MPS_PER_MPH / 1000
    assert hand_kw == pytest.approx(40.20, abs=0.005)
    assert r["cruise_motor_power"] == pytest.approx(hand_kw, rel=1e-12)
    assert r["cruise_battery_power"] == pytest.approx(hand_kw / 0.75, rel=1e-12)
    assert r["equivalent_rolling_resistance_coefficient"] == pytest.approx(25.99 / 5000, rel=1e-12)
    rho = 0.00236 * 515.3788183931961       # slug/ft^3 -> kg/m^3
    assert r["equivalent_drag_area"] == pytest.approx(2 * 0.03257 * N_PER_LBF / MPS_PER_MPH**2 / rho, rel=1e-9)
    # trip: 100 mi at 40 mph, (25.99 + 0.2282*40 + 0.03257*40^2) lbf x 100 mi
    trip_kwh = (25.99 + 0.2282 * 40 + 0.03257 * 1600) * N_PER_LBF * 160934.4 / 3.6e6
    assert r["range_trip_energy"] == pytest.approx(trip_kwh, rel=1e-12)


def test_battery_mass_moves_only_the_rolling_part(tmp_path):
    light = steady_state(_load(tmp_path, dict(measured(), battery=dict(
        variant()["battery"], mass="1000 lb")), "light.yaml").si)
    heavy = steady_state(_load(tmp_path, dict(measured(), battery=dict(
        variant()["battery"], mass="1600 lb")), "heavy.yaml").si)
    for name in ("cruise_drag_force", "range_drag_force", "equivalent_rolling_resistance_coefficient",
                 "equivalent_drag_area"):
        assert heavy[name] == light[name]
    a = 25.99 * N_PER_LBF
    # A m / m_test: 600 lb more adds 25.99 lbf x 600 / 5000
    assert heavy["rolling_resistance"] - light["rolling_resistance"] == pytest.approx(a * 600 / 5000, rel=1e-9)
    assert heavy["cruise_road_load"] - light["cruise_road_load"] == pytest.approx(a * 600 / 5000, rel=1e-9)
    # eq. 15 with f_r = A / (m_test g): W_b = d (D_A + k W0) / (eta D_se - d k), k = A / m_test
    si = light_si = _load(tmp_path, measured(), "m.yaml").si
    k = si["vehicle_road_load_a"] / si["vehicle_road_load_test_mass"]
    d = si["requirements_range"]
    drag = si["vehicle_road_load_b"] * si["requirements_range_speed"] + si["vehicle_road_load_c"] * \
        si["requirements_range_speed"] ** 2
    wb = d * (drag + k * si["vehicle_mass"]) / (si["drivetrain_efficiency"] * si["battery_specific_energy"] - d * k)
    assert steady_state(light_si)["range_required_battery_mass"] == pytest.approx(wb, rel=1e-12)


# --- the paper's terms as coefficients: every output of the coefficient-free build ---------------------
def _paper_as_coefficients(tmp_path):
    paper = loader.load(ROOT / "templates" / "f150.yaml")
    si = paper.si
    m = si["vehicle_mass"] + si["battery_mass"]
    a = si["vehicle_rolling_resistance_coefficient"] * m * si["environment_gravity"]          # f_r m g
    c = 0.5 * si["environment_air_density"] * si["vehicle_drag_coefficient"] * si["vehicle_frontal_area"]
    data = variant(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
                   vehicle__road_load={"a": f"{a!r} N", "b": "0 N*s/m", "c": f"{c!r} kg/m", "test_mass": f"{m!r} kg"})
    # the sensitivity study lists the inputs by key; give both builds the same inputs to vary
    data["studies"]["sensitivity"]["inputs"] = ["vehicle.mass", "battery.mass", "drivetrain.efficiency",
                                                "environment.air_density"]
    base = variant()
    base["studies"]["sensitivity"]["inputs"] = list(data["studies"]["sensitivity"]["inputs"])
    return write_yaml(tmp_path / "paper.yaml", base), write_yaml(tmp_path / "coef.yaml", data)


def _close(a, b, rtol=1e-12):
    if isinstance(a, (bool, str)) or isinstance(b, (bool, str)) or a is None or b is None:
        return a == b
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= rtol * max(abs(a), abs(b)) + 1e-300


def test_paper_terms_as_coefficients_give_every_python_output(tmp_path):
    p_yaml, c_yaml = _paper_as_coefficients(tmp_path)
    p, c = loader.load(p_yaml), loader.load(c_yaml)
    rp, rc = steady_state(p.si), steady_state(c.si)
    assert set(rp) <= set(rc)
    bad = {k: (rp[k], rc[k]) for k in rp if not _close(rp[k], rc[k])}
    assert not bad
    figures_p, figures_c = steady_figures(p, rp), steady_figures(c, rc)
    for fig in ("fig3", "fig4"):
        fp, fc = getattr(figures_p, fig), getattr(figures_c, fig)
        np.testing.assert_allclose(fc["motor_power"], fp["motor_power"], rtol=1e-12)
    np.testing.assert_allclose(figures_c.fig2["specific_energy"], figures_p.fig2["specific_energy"], rtol=1e-12)
    runp, runc = dynamics.simulate_zero_to_sixty(p.si, p.motor), dynamics.simulate_zero_to_sixty(c.si, c.motor)
    assert runc.time_to_60 == pytest.approx(runp.time_to_60, rel=1e-12)
    assert runc.peak_battery_power == pytest.approx(runp.peak_battery_power, rel=1e-12)
    dp, dc = (derive.derive_requirements(vehicle_of(x.si), requirements_of(x.si), x.motor, motor_ratings(x.si)).to_dict()
              for x in (p, c))
    bad = {k: (dp[k], dc[k]) for k in dp if not _close(dp[k], dc[k], 1e-9)}
    assert not bad


def _named_values(path, recalculated):
    """{defined name: value} of single cells: recalculated formulas, else the stored value."""
    wb = openpyxl.load_workbook(path, data_only=True)
    out = {}
    for name, (sheet, cell) in defined_names(path).items():
        if ":" in cell:
            continue
        key = (sheet, cell.replace("$", ""))
        out[name] = recalculated[key] if key in recalculated else wb[sheet][key[1]].value
    return out


def _compare_books(p_book, c_book, p_vals, c_vals):
    skip = {"vehicle_drag_coefficient", "vehicle_rolling_resistance_coefficient", "evbook_name", "evbook_notes"}
    names = [n for n in p_vals if n not in skip and not n.startswith("studies_sensitivity")]
    assert len(names) > 100
    missing = [n for n in names if n not in c_vals]
    assert not missing
    bad = {n: (p_vals[n], c_vals[n]) for n in names if not _close(p_vals[n], c_vals[n])}
    assert not bad, f"{len(bad)} names differ, e.g. {list(bad.items())[:5]}"


@pytest.mark.slow
def test_paper_terms_as_coefficients_give_every_workbook_value_xleval(tmp_path):
    """Both workbooks recalculated from their constants by xleval (LibreOffice below: the same comparison; the
    formulas engine recomputes these formulas in tests/test_crosscheck.py)."""
    p_yaml, c_yaml = _paper_as_coefficients(tmp_path)
    pb, cb = tmp_path / "p.xlsx", tmp_path / "c.xlsx"
    build_workbook(p_yaml, pb)
    build_workbook(c_yaml, cb)
    p_recalculated, c_recalculated = xleval_values(pb), xleval_values(cb)
    _compare_books(pb, cb, _named_values(pb, p_recalculated), _named_values(cb, c_recalculated))
    # and the measured workbook's formulas reproduce its own cached values
    cached = cached_values(cb)
    assert len(cached) > 1000
    # by the product's one rule (rtol 1e-9, atol 1e-12): the LiveRun sheet's |live - Python| gaps are
    # differences of nearly equal numbers, ~1e-6 with rounding noise of ~1e-14 between two engines
    assert [k for k in cached if differs(cached[k], c_recalculated[k], rtol=1e-9)] == []


@pytest.mark.libreoffice
def test_paper_terms_as_coefficients_give_every_workbook_value_libreoffice(tmp_path):
    require_libreoffice()
    p_yaml, c_yaml = _paper_as_coefficients(tmp_path)
    pb, cb = tmp_path / "p.xlsx", tmp_path / "c.xlsx"
    build_workbook(p_yaml, pb)
    build_workbook(c_yaml, cb)
    lo = recalculate_libreoffice([pb, cb], outdir=tmp_path / "lo")
    _compare_books(pb, cb, _named_values(pb, lo[pb]), _named_values(cb, lo[cb]))


def test_workbook_shows_the_split_as_live_formulas(tmp_path):
    book = tmp_path / "epa.xlsx"
    build_workbook(EPA, book)
    dn = defined_names(book)
    wb = openpyxl.load_workbook(book)
    def unwrapped(text):
        """The equation inside issue 9's error guard =IFERROR(<equation>,"n/a: see Checks")."""
        head, tail = "=IFERROR(", ',"n/a: see Checks")'
        return "=" + text[len(head):-len(tail)] if text.startswith(head) and text.endswith(tail) else text

    formula = {n: unwrapped(wb[dn[n][0]][dn[n][1].replace("$", "")].value) for n in
               ("rolling_resistance", "cruise_drag_force", "equivalent_rolling_resistance_coefficient",
                "equivalent_drag_area", "resistance_per_mass")}
    assert formula["rolling_resistance"] == "=vehicle_road_load_a*total_mass/vehicle_road_load_test_mass"
    assert formula["cruise_drag_force"] == \
        "=vehicle_road_load_b*requirements_cruise_speed+vehicle_road_load_c*requirements_cruise_speed^2"
    assert formula["equivalent_rolling_resistance_coefficient"] == \
        "=vehicle_road_load_a/(vehicle_road_load_test_mass*environment_gravity)"
    assert formula["equivalent_drag_area"] == "=2*vehicle_road_load_c/environment_air_density"
    assert "equivalent_rolling_resistance_coefficient" in formula["resistance_per_mass"]
    # edit the battery mass as an engineer would: only the rolling part moves
    sheet, cell = dn["battery_mass"]
    row = cell.replace("$", "").lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ")
    # compiled once, the two results and their precedents only; calculate() leaves the model as loaded
    model = FormulasModel(book, outputs=[(dn[n][0], dn[n][1].replace("$", ""))
                                         for n in ("cruise_drag_force", "rolling_resistance")])
    base = model.calculate()
    edited = model.calculate({(sheet, f"C{row}"): 1600.0})      # lb, as typed
    at = lambda vals, n: vals[(dn[n][0], dn[n][1].replace("$", ""))]  # noqa: E731
    assert at(edited, "cruise_drag_force") == pytest.approx(at(base, "cruise_drag_force"), rel=1e-15)
    assert at(edited, "rolling_resistance") - at(base, "rolling_resistance") == \
        pytest.approx(25.99 * N_PER_LBF * 600 / 5000, rel=1e-9)


# --- the 0-60 run and gradeability against an independent calculation --------------------------------
def _independent_accel(si, motor, v, grade=0.0):
    """Eq. 17 with F_x = min(eq. 21 with the battery cap, eq. 23), measured road load; written here."""
    G, r, P = si["drivetrain_gear_ratio"], si["vehicle_wheel_radius"], si["battery_max_power"]
    m = si["vehicle_mass"] + si["battery_mass"]
    g = si["environment_gravity"]
    w = G * v / r
    ws, ts, es = motor.speed, motor.torque, motor.efficiency
    torque = np.where(w <= ws[-1], np.interp(w, ws, ts), 0.0)
    eff = np.interp(w, ws, es)
    with np.errstate(divide="ignore"):
        torque = np.where(w > 0, np.minimum(torque, P * eff / np.where(w > 0, w, 1.0)), torque)
    f_power = G * torque / r
    drag = si["vehicle_road_load_b"] * v + si["vehicle_road_load_c"] * v * v
    rx = si["vehicle_road_load_a"] * m / si["vehicle_road_load_test_mass"]
    lift = 0.5 * si["environment_air_density"] * v * v * si["vehicle_lift_coefficient"] * si["vehicle_frontal_area"]
    L, h, ha, mu = si["vehicle_wheelbase"], si["vehicle_cg_height"], si["vehicle_drag_height"], \
        si["environment_road_friction_coefficient"]
    b = L * (1 - si["vehicle_front_weight_fraction"])          # front axle to CG
    limit = mu / (L - mu * h) * (drag * ha - (drag + rx) * h - L / 2 * lift + m * g * b * math.cos(grade))  # eq. 23
    force = np.minimum(f_power, limit)
    return (force - rx - drag - m * g * math.sin(grade)) / m, f_power, limit


@pytest.mark.parametrize("gear,mu,axle", [(10.0, 0.95, "rear"), (13.0, 0.7, "rear")],
                         ids=["template", "traction-limited"])
def test_zero_to_sixty_with_coastdown_against_an_independent_quadrature(gear, mu, axle):
    inp = loader.load(EPA)
    si = dict(inp.si, drivetrain_gear_ratio=gear, environment_road_friction_coefficient=mu, vehicle_driven_axle=axle)
    motor = inp.motor
    v = np.linspace(0.0, 60 * MPS_PER_MPH, 400001)
    acc, f_power, limit = _independent_accel(si, motor, v)
    assert np.all(acc > 0)
    t60 = np.trapezoid(1.0 / acc, v)                              # t = integral dV / a(V)
    run = dynamics.simulate_zero_to_sixty(si, motor)
    assert run.time_to_60 == pytest.approx(t60, abs=2e-5)
    share = run.traction_limited_share
    assert (share > 0) == bool(np.any(limit < f_power))
    if gear == 10.0:
        # the measured road load is lower than the paper's estimate: quicker than the paper vehicle's 8.56 s
        paper = loader.load(ROOT / "templates" / "f150.yaml")
        assert run.time_to_60 < dynamics.simulate_zero_to_sixty(paper.si, motor).time_to_60
    else:
        assert share > 0


def test_gradeability_with_coastdown_by_hand():
    inp = loader.load(EPA)
    si, motor = inp.si, inp.motor
    v = si["requirements_grade_speed"]
    got = derive.max_grade_at_speed(vehicle_of(si), motor, si["requirements_grade_speed"])
    m, g = si["vehicle_mass"] + si["battery_mass"], si["environment_gravity"]
    _, f_power, _ = _independent_accel(si, motor, np.array(v))
    drag = si["vehicle_road_load_b"] * v + si["vehicle_road_load_c"] * v * v
    rx = si["vehicle_road_load_a"] * m / si["vehicle_road_load_test_mass"]
    theta = math.asin((float(f_power) - rx - drag) / (m * g))     # power limited: F = R_x + D_A + W sin(theta)
    _, _, limit = _independent_accel(si, motor, np.array(v), theta)
    assert float(limit) > float(f_power)                          # the tyres do not limit here
    assert got.grade == pytest.approx(theta, rel=1e-9)


# --- the donor command -------------------------------------------------------------------------------
def test_donor_command_prints_a_block_that_builds(tmp_path):
    res = CliRunner().invoke(main, ["donor", "ford", "f-150", "2wd", "5000", "--pick", "1"])
    assert res.exit_code == 0, res.output
    block = yaml.safe_load(res.output)["vehicle"]["road_load"]
    assert block == EPA_BLOCK
    data = variant(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
                   vehicle__road_load=block)
    y = write_yaml(tmp_path / "donor.yaml", data)
    out = tmp_path / "donor.xlsx"
    res = CliRunner().invoke(main, ["build", str(y), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "40.20 kW" in res.output


def test_donor_command_table_and_no_match():
    res = CliRunner().invoke(main, ["donor", "bolt"])
    assert res.exit_code == 0 and "BOLT EV" in res.output and "Charge Depleting UDDS" in res.output
    assert "--pick" in res.output
    res = subprocess.run([sys.executable, "-m", "evbook.cli", "donor", "tractor", "9000"], capture_output=True,
                         text=True)
    assert res.returncode == 1 and res.stdout == ""
    assert res.stderr.strip().splitlines() == \
        ["evbook: error: no vehicle in the EPA 2022 test car list matches 'tractor 9000'"]


def test_export_and_rebuild_keep_the_road_load(tmp_path):
    book = tmp_path / "epa.xlsx"
    build_workbook(EPA, book)
    res = CliRunner().invoke(main, ["export", str(book), "-o", str(tmp_path / "back.yaml")])
    assert res.exit_code == 0, res.output
    back = yaml.safe_load((tmp_path / "back.yaml").read_text())
    assert back["vehicle"]["road_load"] == EPA_BLOCK
    assert "drag_coefficient" not in back["vehicle"]
    assert loader.load(tmp_path / "back.yaml").si == loader.load(EPA).si


@pytest.mark.parametrize("name,other", [("vehicle_road_load_a", 60.0), ("vehicle_road_load_b", 8.0),
                                        ("vehicle_road_load_c", 1.4), ("vehicle_road_load_test_mass", 1500.0)])
def test_grid_overrides_of_the_measured_road_load_match_single_runs(name, other):
    from evbook.model.grid import zero_to_sixty_grid

    inp = loader.load(EPA)
    # a high gear on a slippery road: partly traction limited, so the B V term enters eq. 23 too
    si = dict(inp.si, drivetrain_gear_ratio=13.0, environment_road_friction_coefficient=0.7)
    values = np.array([si[name], other])
    res = zero_to_sixty_grid(si, inp.motor, **{name: values})
    for k, value in enumerate(values):
        run = dynamics.simulate_zero_to_sixty(dict(si, **{name: value}), inp.motor)
        assert res.time_to_60[k] == pytest.approx(run.time_to_60, abs=1e-6)
    assert 0 < res.traction_limited_share[0] < 1
    assert abs(res.time_to_60[1] / res.time_to_60[0] - 1) > 1e-4


@pytest.mark.parametrize("template", ["ioniq5_awd.yaml", "bolt_ev.yaml"])
def test_paper_terms_as_coefficients_with_the_powertrain_models(tmp_path, template):
    """Datasheet motors, AWD, acceleration targets (issue 12): the same equality, cached values of every name."""
    src = ROOT / "templates" / template
    data = yaml.safe_load(src.read_text())
    si = loader.load(src).si
    m = si["vehicle_mass"] + si["battery_mass"]
    a = si["vehicle_rolling_resistance_coefficient"] * m * si["environment_gravity"]
    c = 0.5 * si["environment_air_density"] * si["vehicle_drag_coefficient"] * si["vehicle_frontal_area"]
    coef = yaml.safe_load(src.read_text())
    del coef["vehicle"]["drag_coefficient"], coef["vehicle"]["rolling_resistance_coefficient"]
    coef["vehicle"]["road_load"] = {"a": f"{a!r} N", "b": "0 N*s/m", "c": f"{c!r} kg/m", "test_mass": f"{m!r} kg"}
    for d in (data, coef):
        d.get("studies", {}).pop("sensitivity", None)
    pb, cb = tmp_path / "p.xlsx", tmp_path / "c.xlsx"
    build_workbook(write_yaml(tmp_path / "p.yaml", data), pb)
    build_workbook(write_yaml(tmp_path / "c.yaml", coef), cb)
    _compare_books(pb, cb, _named_values(pb, {}), _named_values(cb, {}))
