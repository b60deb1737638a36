"""Issue-12 inputs end to end: loader forms and errors, templates, workbook names, round trip."""

from __future__ import annotations

import math
from pathlib import Path

import openpyxl
import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.errors import InputError
from evbook.io.loader import from_data, load
from evbook.io.powertrain_inputs import MotorDatasheet
from evbook.model.vehicle_parameters import vehicle_of
from vehicles import sixty_target

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = {name: ROOT / "templates" / f"{name}.yaml" for name in ("bolt_ev", "ioniq5_awd", "env200_van")}
RPM = math.pi / 30


def data(name):
    return yaml.safe_load(TEMPLATES[name].read_text())


def test_datasheet_and_awd_forms_load_in_si():
    bolt = load(TEMPLATES["bolt_ev"])
    m = bolt.motors["front"]
    assert isinstance(m, MotorDatasheet) and bolt.motor is None
    assert (m.peak_torque, m.peak_power) == (360.0, 150e3)
    assert m.max_speed == pytest.approx(8810 * RPM, rel=1e-15)
    assert bolt.si["vehicle_rotating_mass"] == 40.0 and bolt.si["drivetrain_gear_efficiency"] == 0.97
    assert [t.name for t in bolt.acceleration][0] == "acceleration_0mph_60mph_time"
    ioniq = load(TEMPLATES["ioniq5_awd"])
    assert set(ioniq.motors) == {"front", "rear"} and ioniq.si["vehicle_driven_axle"] == "all"
    assert ioniq.si["vehicle_top_speed_limit"] == pytest.approx(185 / 3.6, rel=1e-15)
    f150 = load(ROOT / "templates" / "f150.yaml")
    assert not f150.uses_powertrain and "vehicle_rotating_mass" not in f150.si


def test_zero_to_sixty_is_the_shorthand():
    """Without a list, requirements.zero_to_sixty is the 0-60 mph target of every vehicle: its requirements
    are the derived block's zero_to_sixty_* (one name each, not also an acceleration_0mph_60mph_* copy)."""
    from evbook.model.acceleration import powertrain_of
    from evbook.physics import derive

    d = data("bolt_ev")
    del d["requirements"]["acceleration"]
    inp = from_data(d)
    assert inp.acceleration == () and inp.si["requirements_zero_to_sixty"] == 7.0
    req = derive.required_battery_power(vehicle_of(inp.si), powertrain_of(inp), sixty_target(inp.si))
    assert req.target == 7.0


@pytest.mark.parametrize("change, key, words", [
    (lambda d: d.update(front_motor=d.pop("motor")), "front_motor", "only with vehicle.driven_axle: all"),
    (lambda d: d["vehicle"].update(driven_axle="all"), "motor", "give front_motor and rear_motor"),
    (lambda d: d["motor"].update(max_speed="1000 rpm"), "motor.max_speed", "base speed"),
    (lambda d: d["motor"].update(peak_torqe="3 N*m"), "motor.peak_torqe", "did you mean 'peak_torque'"),
    (lambda d: d["motor"].update(peak_power="150 N*m"), "motor.peak_power", "power"),
    (lambda d: d["motor"].update(efficiency=1.3), "motor.efficiency", "(0, 1]"),
    (lambda d: d["motor"].update(efficiency=[["0 rpm", 0.8], ["0 rpm", 0.9]]), "motor.efficiency[1]", "increase"),
    (lambda d: d["drivetrain"].update(gear_efficiency=1.2), "drivetrain.gear_efficiency", ""),
    (lambda d: d["vehicle"].update(rotating_mass="-3 kg"), "vehicle.rotating_mass", ""),
    (lambda d: d["vehicle"].update(top_speed_limit="0 km/h"), "vehicle.top_speed_limit", ""),
    (lambda d: d["requirements"].update(acceleration=[{"from": "0 mph", "to": "60 mph"}]),
     "requirements.acceleration[0].within", "missing"),
])
def test_bad_inputs_name_the_key(change, key, words):
    d = data("bolt_ev")
    change(d)
    with pytest.raises(InputError) as exc:
        from_data(d)
    assert key in str(exc.value) and words in str(exc.value)


def test_awd_needs_both_motors():
    d = data("ioniq5_awd")
    del d["rear_motor"]
    with pytest.raises(InputError, match="rear_motor"):
        from_data(d)


@pytest.mark.parametrize("name", sorted(TEMPLATES))
def test_templates_build_and_read_back(tmp_path, name, template_books):
    out = template_books[name]                  # the template built once for the run (tests/conftest.py); read only
    runner = CliRunner()
    wb = openpyxl.load_workbook(out)
    inp = load(TEMPLATES[name])
    for t in inp.acceleration:
        assert t.name in wb.defined_names
        stem = t.name[: -len("_time")]
        assert f"{stem}_required_battery_power" in wb.defined_names
        assert f"{stem}_required_torque_scale" in wb.defined_names
    # every powertrain gets the derived requirements under the paper vehicle's names
    for name in ("top_speed", "gear_ratio_min", "gear_ratio_max", "max_grade_at_speed", "max_start_grade",
                 "zero_to_sixty_required_battery_power", "zero_to_sixty_required_torque_scale",
                 "rated_motor_torque"):
        assert name in wb.defined_names, name
    assert "powertrain_top_speed" not in wb.defined_names and "powertrain_gear_ratio_max" not in wb.defined_names
    assert "powertrain_spec" not in wb.defined_names
    assert "Dynamic" in wb.sheetnames and "Trace" in wb.sheetnames       # from evbook.physics.powertrain_run
    assert "zero_to_sixty_time" in wb.defined_names
    res = runner.invoke(main, ["check", str(out)])
    assert res.exit_code == 0, res.output
    exported = tmp_path / "back.yaml"
    assert runner.invoke(main, ["export", str(out), "-o", str(exported)]).exit_code == 0
    back = load(exported)
    assert back.si == inp.si
    assert back.motors == inp.motors and back.acceleration == inp.acceleration


def test_limiter_sets_top_speed_in_the_workbook(tmp_path):
    out = tmp_path / "van.xlsx"
    assert CliRunner().invoke(main, ["build", str(TEMPLATES["env200_van"]), "-o", str(out)]).exit_code == 0
    wb = openpyxl.load_workbook(out)
    dest = list(wb.defined_names["top_speed"].destinations)[0]
    assert wb[dest[0]][dest[1].replace("$", "")].value == pytest.approx(123.0, rel=1e-12)


@pytest.mark.slow
def test_paper_vehicle_with_rotating_mass_gear_loss_and_limiter(tmp_path):
    """The F-150 (motor table) keeps its Dynamic sheet; the run honours the new keys and watches them."""
    from _time_oracle import simulate_zero_to_sixty

    d = yaml.safe_load((ROOT / "templates" / "f150.yaml").read_text())
    d["vehicle"].update(rotating_mass="60 kg", top_speed_limit="150 km/h")
    d["drivetrain"]["gear_efficiency"] = 0.95
    src = tmp_path / "f150_mrot.yaml"
    src.write_text(yaml.safe_dump(d, sort_keys=False))
    out = tmp_path / "f150_mrot.xlsx"
    runner = CliRunner()
    res = runner.invoke(main, ["build", str(src), "-o", str(out)])
    assert res.exit_code == 0, res.output
    wb = openpyxl.load_workbook(out)
    assert "Dynamic" in wb.sheetnames and "powertrain_spec" not in wb.defined_names
    dest = list(wb.defined_names["zero_to_sixty_time"].destinations)[0]
    inp = load(src)
    # an independent integrator in time, converged (the workbook's is a quadrature in speed)
    expected = simulate_zero_to_sixty(inp.si, inp.motor, rtol=1e-12, atol=1e-12).time_to_60
    plain = simulate_zero_to_sixty(load(ROOT / "templates" / "f150.yaml").si, inp.motor).time_to_60
    assert wb[dest[0]][dest[1].replace("$", "")].value == pytest.approx(expected, rel=1e-10)
    assert expected > plain + 0.3                       # 60 kg and a 5 % gear loss cost time
    keys = [c.value for c in wb["Dynamic"]["A"]]
    assert {"vehicle.rotating_mass", "drivetrain.gear_efficiency", "vehicle.top_speed_limit"} <= set(keys)
    top = list(wb.defined_names["top_speed"].destinations)[0]
    assert wb[top[0]][top[1].replace("$", "")].value == pytest.approx(150.0, rel=1e-12)
    assert runner.invoke(main, ["check", str(out)]).exit_code == 0
