"""The Dynamic and Trace sheets of datasheet-motor and all-wheel-drive vehicles (issue 12).

The trace of :func:`evbook.physics.powertrain_run.zero_to_sixty` is checked
against things it does not compute itself: closed forms (constant force, no
road load: V = F t / (m + m_rot), x = F t^2 / (2 (m + m_rot)), the normal loads
of eq. 20 at a known force), an RK4 integration *in time* of the AWD model
written here from eqs. 17-23, and the paper's solve_ivp engine
(:mod:`evbook.physics.traction`) for a table motor on one axle. The workbook
tests close the loop on the templates: the staleness flag follows an edit of
the battery mass (formulas engine), check reports it, build --from equals a
build from the edited YAML, export and diff round-trip.
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import openpyxl
import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.io.loader import load
from evbook.physics import powertrain as pt
from _time_oracle import simulate_zero_to_sixty
from evbook.physics.powertrain_run import zero_to_sixty
from evbook.verify.engines import defined_names

from _awd_oracle import awd_forces
from _xlsx import charts_on_sheet
from vehicles import ROOT, TEMPLATE, bare
from evbook.model.vehicle_parameters import vehicle_of

SIXTY = 26.8224
TEMPLATES = {name: ROOT / "templates" / f"{name}.yaml" for name in ("bolt_ev", "ioniq5_awd")}

FRONT = pt.DatasheetMotor(peak_torque=240.0, peak_power=150e3, max_speed=18000 * math.pi / 30, efficiency=0.92)
REAR = pt.DatasheetMotor(peak_torque=420.0, peak_power=220e3, max_speed=18000 * math.pi / 30, efficiency=0.94)


def awd_car(**changes):
    """A dual-motor saloon (test vehicle, not a template)."""
    si = dict(load(TEMPLATE).si)
    si.update(vehicle_mass=1700.0, battery_mass=480.0, vehicle_frontal_area=2.22, vehicle_drag_coefficient=0.23,
              vehicle_lift_coefficient=0.1, vehicle_wheelbase=2.875, vehicle_cg_height=0.46,
              vehicle_drag_height=0.55, vehicle_front_weight_fraction=0.48, vehicle_wheel_radius=0.334,
              drivetrain_gear_ratio=9.0, battery_max_power=330e3, environment_road_friction_coefficient=0.8,
              environment_grade=0.02, vehicle_rotating_mass=45.0, drivetrain_gear_efficiency=0.97)
    si.update(changes)
    return si


def _rk4_awd(si, front, rear, t_samples, dt=2e-4):
    """RK4 in time of the AWD model, written from eqs. 17-23 without evbook.physics.powertrain.

    Returns speeds [m/s], distances [m] and (F_f, F_r, W_f, W_r, T_f, T_r) at ``t_samples`` [s]; the forces
    are the test oracle's (tests/_awd_oracle.py).
    """
    forces = awd_forces(si, front, rear)

    def rhs(y):
        return np.array([y[1], forces(y[1])[0]])          # x' = V, V' = a(V)

    out_v, out_x, out_f = [], [], []
    t, y = 0.0, np.array([0.0, 0.0])
    for ts in t_samples:
        while t < ts - 1e-12:
            h_ = min(dt, ts - t)
            k1 = rhs(y)
            k2 = rhs(y + 0.5 * h_ * k1)
            k3 = rhs(y + 0.5 * h_ * k2)
            k4 = rhs(y + h_ * k3)
            y = y + h_ / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += h_
        out_x.append(y[0])
        out_v.append(y[1])
        out_f.append(forces(y[1])[1])
    return np.array(out_v), np.array(out_x), np.array(out_f)


# ---------------------------------------------------------------------------
# The trace
# ---------------------------------------------------------------------------
def test_awd_trace_agrees_with_an_independent_integration_in_time():
    si = awd_car()
    run, tr = zero_to_sixty(vehicle_of(si), pt.Powertrain(front=FRONT, rear=REAR), dt=0.05)
    assert run.reached and run.traction_limited_share > 0.2           # the tyre limits matter in this case
    v, x, f = _rk4_awd(si, FRONT, REAR, tr.time[:-1])
    assert np.max(np.abs(tr.speed[:-1] - v)) < 1e-6                   # m/s
    assert np.max(np.abs(tr.distance[:-1] - x)) < 1e-5                # m
    for col, field in enumerate(("front_force", "rear_force", "front_normal_load", "rear_normal_load",
                                 "front_motor_torque", "rear_motor_torque")):
        got = getattr(tr, field)[:-1]
        # away from the instants where an axle reaches its tyre limit (a kink: the force jumps in slope)
        assert np.max(np.abs(got - f[:, col])) < 1e-3 * max(1.0, np.max(np.abs(f[:, col]))), field
    # the end: 60 mph at the run's time
    assert tr.speed[-1] == SIXTY and tr.time[-1] == run.time_to_60
    # each axle at most its tyre limit and its motor; normal loads sum to W cos(theta) - L_A
    assert np.all(tr.front_force <= tr.front_tyre_limit * (1 + 1e-12))
    assert np.all(tr.rear_force <= tr.rear_tyre_limit * (1 + 1e-12))
    m = si["vehicle_mass"] + si["battery_mass"]
    lift = 0.5 * si["environment_air_density"] * tr.speed**2 * si["vehicle_lift_coefficient"] * si["vehicle_frontal_area"]
    total = m * si["environment_gravity"] * math.cos(si["environment_grade"]) - lift
    assert np.max(np.abs(tr.front_normal_load + tr.rear_normal_load - total)) < 1e-9 * total[0]


@pytest.mark.parametrize("m_rot, eta_g, axle", [(0.0, 1.0, "rear"), (60.0, 0.95, "front"), (40.0, 0.9, "all")])
def test_constant_force_trace_closed_form(m_rot, eta_g, axle):
    """No road load, grip and battery unlimited: V = F t / (m + m_rot), x = F t^2 / (2 (m + m_rot))."""
    si = bare(load(TEMPLATE).si, vehicle_rotating_mass=m_rot, drivetrain_gear_efficiency=eta_g,
              environment_road_friction_coefficient=5.0, vehicle_cg_height=0.4)
    motor = pt.DatasheetMotor(peak_torque=300.0, peak_power=1e9, max_speed=4000.0, efficiency=0.9)
    powertrain = pt.Powertrain(front=motor, rear=motor) if axle == "all" else pt.Powertrain.single(axle, motor)
    run, tr = zero_to_sixty(vehicle_of(si), powertrain, dt=0.05)
    m = si["vehicle_mass"] + si["battery_mass"]
    force = (2 if axle == "all" else 1) * eta_g * si["drivetrain_gear_ratio"] * 300.0 / si["vehicle_wheel_radius"]
    a = force / (m + m_rot)
    assert run.time_to_60 == pytest.approx(SIXTY / a, rel=1e-12)
    np.testing.assert_allclose(tr.speed, a * tr.time, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(tr.distance, 0.5 * a * tr.time**2, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(tr.acceleration, a, rtol=1e-12)
    # eq. 20 with no drag, lift or rolling resistance: W_r = (F h + W b) / L
    L, h = si["vehicle_wheelbase"], si["vehicle_cg_height"]
    b = L * (1 - si["vehicle_front_weight_fraction"])
    weight = m * si["environment_gravity"]
    np.testing.assert_allclose(tr.rear_normal_load, (force * h + weight * b) / L, rtol=1e-12)
    np.testing.assert_allclose(tr.front_normal_load, weight - (force * h + weight * b) / L, rtol=1e-12)
    assert not tr.traction_limited.any() and not tr.battery_limited.any()
    assert run.peak_motor_torque == pytest.approx(600.0 if axle == "all" else 300.0, rel=1e-12)


def test_one_axle_table_motor_trace_equals_the_papers_solve_ivp_engine():
    """The F-150 (motor table, rear axle) through the powertrain trace and through physics.traction."""
    inputs = load(TEMPLATE)
    run, tr = zero_to_sixty(vehicle_of(inputs.si), pt.Powertrain.single("rear", inputs.motor), dt=0.05)
    ref = simulate_zero_to_sixty(inputs.si, inputs.motor, rtol=1e-10, atol=1e-10)
    rt = ref.trace(0.05)
    assert run.time_to_60 == pytest.approx(ref.time_to_60, abs=1e-7)
    assert len(tr.time) == len(rt.time)
    assert np.max(np.abs(tr.speed - rt.speed)) < 1e-6
    assert np.max(np.abs(tr.distance - rt.distance)) < 1e-5
    assert np.max(np.abs(tr.traction_limit - rt.traction_limit)) < 1e-3       # eq. 23 [N]
    assert run.peak_battery_power == pytest.approx(ref.peak_battery_power, rel=1e-9)
    assert run.traction_limited_share == pytest.approx(ref.traction_limited_share, abs=1e-6)


def test_a_run_stopped_by_the_limiter_ends_at_it():
    si = awd_car(vehicle_top_speed_limit=20.0)
    run, tr = zero_to_sixty(vehicle_of(si), pt.Powertrain(front=FRONT, rear=REAR))
    assert not run.reached and "limiter" in run.reason and math.isnan(run.time_to_60)
    assert tr.speed[-1] == 20.0 and np.all(np.diff(tr.speed) > 0)
    full = pt.acceleration_runs(vehicle_of(si), pt.Powertrain(front=FRONT, rear=REAR), 0.0, 20.0)
    assert tr.time[-1] == pytest.approx(float(full.time), rel=1e-9)


# ---------------------------------------------------------------------------
# The workbooks
# ---------------------------------------------------------------------------
def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


@pytest.fixture(scope="module")
def books(tmp_path_factory):
    root = tmp_path_factory.mktemp("ptbooks")
    out = {}
    for name, src in TEMPLATES.items():
        x = root / f"{name}.xlsx"
        res = run("build", src, "-o", x)
        assert res.exit_code == 0, res.output
        out[name] = x
    return out


def _value(wb, name):
    sheet, ref = defined_names_of(wb)[name]
    return wb[sheet][ref].value


def defined_names_of(wb):
    out = {}
    for name, dn in wb.defined_names.items():
        sheet, ref = next(iter(dn.destinations))
        out[name] = (sheet, ref.replace("$", ""))
    return out


@pytest.mark.parametrize("name", ["bolt_ev", "ioniq5_awd"])
def test_dynamic_and_trace_sheets_hold_the_run(books, name):
    wb = openpyxl.load_workbook(books[name], data_only=True)
    assert {"Dynamic", "Trace"} <= set(wb.sheetnames)
    inputs = load(TEMPLATES[name])
    from evbook.model.acceleration import powertrain_of
    ref = pt.acceleration_runs(vehicle_of(inputs.si), powertrain_of(inputs), 0.0, SIXTY)
    assert _value(wb, "zero_to_sixty_time") == pytest.approx(float(ref.time), rel=1e-12)
    assert _value(wb, "zero_to_sixty_status") == ("PASS" if ref.time <= inputs.si["requirements_zero_to_sixty"]
                                                  else "FAIL")
    assert _value(wb, "dynamic_results_stale") is False
    ws = wb["Trace"]
    heads = [c.value for c in ws[6]]
    rows = [r for r in ws.iter_rows(min_row=7, values_only=True) if isinstance(r[0], (int, float))]
    assert rows[-1][0] == pytest.approx(float(ref.time), rel=1e-12) and rows[-1][2] == pytest.approx(60.0, rel=1e-12)
    if name == "ioniq5_awd":
        assert {"Front motor torque [N*m]", "Rear motor torque [N*m]", "Front normal load W_f (eq. 18) [N]",
                "Rear normal load W_r (eq. 20) [N]", "Front tyre limit mu W_f [N]"} <= set(heads)
        assert "peak_front_motor_torque" in wb.defined_names and "peak_rear_motor_torque" in wb.defined_names
        # at the start both motors give their peak torque (255 and 350 N*m), unless an axle slips
        i_f, i_r = heads.index("Front motor torque [N*m]"), heads.index("Rear motor torque [N*m]")
        assert rows[0][i_f] == pytest.approx(255.0, rel=1e-12) or rows[0][heads.index("Front at tyre limit? [-]")]
        assert rows[0][i_r] == pytest.approx(350.0, rel=1e-12) or rows[0][heads.index("Rear at tyre limit? [-]")]
    else:
        assert "Traction limit F_xmax (eq. 23) [N]" in heads and "Motor torque [N*m]" in heads
    assert charts_on_sheet(books[name], "Trace") == 1          # Fig. 8
    assert charts_on_sheet(books[name], "Dynamic") == 1        # Fig. 9
    assert charts_on_sheet(books[name], "Summary") == 3        # Figs. 3, 8, 9


@pytest.mark.parametrize("name", ["bolt_ev", "ioniq5_awd"])
def test_staleness_flag_follows_a_battery_mass_edit(books, name):
    from evbook.verify.engines import FormulasModel

    path = books[name]
    dn = defined_names(path)
    sheet, ref = dn["battery_mass"]
    row = int(ref.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ$").replace("$", ""))
    model = FormulasModel(path, outputs=[dn["dynamic_results_stale"]])      # the flag and its precedents only
    assert model.calculate({})[dn["dynamic_results_stale"]] is False
    assert model.calculate({(sheet, f"C{row}"): 600.0})[dn["dynamic_results_stale"]] is True
    # the range (not an input of the run) leaves it current: the flag does not depend on its cell at all
    sheet_r, ref_r = dn["requirements_range"]
    row_r = int(ref_r.replace("$", "").lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    with pytest.raises(KeyError, match="depends on that cell"):
        model.calculate({(sheet_r, f"C{row_r}"): 300.0})


@pytest.mark.slow
def test_check_rebuild_export_diff_round_trip_the_awd_workbook(books, tmp_path):
    src = TEMPLATES["ioniq5_awd"]
    book = tmp_path / "ioniq.xlsx"
    shutil.copyfile(books["ioniq5_awd"], book)
    assert run("check", book).exit_code == 0
    sheet, ref = defined_names(book)["battery_mass"]
    row = int(ref.replace("$", "").lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    wb = openpyxl.load_workbook(book)
    wb[sheet][f"C{row}"].value = 600
    wb.save(book)
    res = run("check", book)
    assert res.exit_code == 1
    assert "battery.mass  470 kg → 600 kg" in res.output
    assert "stale:" in res.output and "zero_to_sixty_time" in res.output and "evbook build --from" in res.output
    rebuilt = tmp_path / "rebuilt.xlsx"
    res = run("build", "--from", book, "-o", rebuilt)
    assert res.exit_code == 0, res.output
    assert run("check", rebuilt).exit_code == 0
    # the same numbers as a build from the YAML with 600 kg
    d = yaml.safe_load(src.read_text())
    d["battery"]["mass"] = "600 kg"
    y = tmp_path / "ioniq600.yaml"
    y.write_text(yaml.safe_dump(d, sort_keys=False))
    ref_book = tmp_path / "ref.xlsx"
    assert run("build", y, "-o", ref_book).exit_code == 0
    wa, wr = (openpyxl.load_workbook(p, data_only=True) for p in (rebuilt, ref_book))
    for name in ("zero_to_sixty_time", "peak_front_motor_torque", "peak_battery_power",
                 "acceleration_0kmh_100kmh_time"):
        assert _value(wa, name) == pytest.approx(_value(wr, name), rel=1e-12), name
    inputs = load(y)
    from evbook.model.acceleration import powertrain_of
    assert _value(wa, "zero_to_sixty_time") == pytest.approx(
        float(pt.acceleration_runs(vehicle_of(inputs.si), powertrain_of(inputs), 0.0, SIXTY).time), rel=1e-12)
    # export gives back the file's inputs and blocks
    back = tmp_path / "back.yaml"
    assert run("export", rebuilt, "-o", back).exit_code == 0
    assert load(back).motors == inputs.motors and load(back).acceleration == inputs.acceleration
    assert load(back).si == inputs.si
    # diff names the typed input first and the moved 0-60 time
    res = run("diff", books["ioniq5_awd"], rebuilt)
    assert res.exit_code == 1
    assert res.output.index("battery.mass") < res.output.index("zero_to_sixty_time")


@pytest.mark.libreoffice
def test_battery_mass_typed_in_libreoffice_greys_the_awd_results(books, tmp_path):
    """Typed over UNO as a user would: the Python results of the AWD workbook read STALE; check and
    build --from see the edit."""
    from _lo import require_libreoffice
    from _uno import start_uno_office
    from evbook.workbook.book_file import name_ref, open_workbook

    require_libreoffice()
    original = books["ioniq5_awd"]
    sheet, _, row, _ = name_ref(open_workbook(original), "battery_mass")
    office = start_uno_office()
    try:
        saved = office.save_as(original, tmp_path / "typed.xlsx", [(sheet, f"C{row}", 600)])
    finally:
        office.close()
    wv = openpyxl.load_workbook(saved, data_only=True)
    assert _value(wv, "dynamic_results_stale") is True
    for name in ("Dynamic", "Trace", "Requirements"):
        assert wv[name]["B2"].value == "STALE – rebuild", name
    assert _value(wv, "zero_to_sixty_status") == "STALE"
    assert _value(wv, "checks_model") is True                 # only the staleness check fails
    res = run("check", saved)
    assert res.exit_code == 1 and "battery.mass  470 kg → 600 kg" in res.output and "stale:" in res.output
    rebuilt = tmp_path / "rebuilt.xlsx"
    assert run("build", "--from", saved, "-o", rebuilt).exit_code == 0
    wr = openpyxl.load_workbook(rebuilt, data_only=True)
    assert _value(wr, "dynamic_results_stale") is False
    assert _value(wr, "zero_to_sixty_time") > _value(openpyxl.load_workbook(original, data_only=True),
                                                      "zero_to_sixty_time")   # 130 kg more: slower
