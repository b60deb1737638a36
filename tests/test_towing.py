"""Towing: eqs. 1-4 and 11 with a trailer, as live formulas, against hand calculations written here."""

from __future__ import annotations

import math

import pytest
from click.testing import CliRunner

from _xlsx import named_values
from evbook.cli import main
from evbook.io.loader import load
from evbook.workbook.build import build_workbook
from vehicles import template_data, write_yaml

TOWING = {"trailer_mass": "3000 lb", "frontal_area_increment": "1 m^2", "speed": "55 mph", "grade": "3 %",
          "range": "50 mi"}


def _towing(tmp_path, name="tow", motor=None, **towing):
    data = template_data()
    data["requirements"]["towing"] = dict(TOWING, **towing)
    if motor:
        data["motor"].update(motor)
    return write_yaml(tmp_path / f"{name}.yaml", data)


def by_hand(si):
    """Road load with the trailer on the towing grade and on the trip's grade [N], power [W], range [m]."""
    m = si["vehicle_mass"] + si["battery_mass"] + 3000 * 0.45359237           # 3000 lb
    g, v = si["environment_gravity"], 55 * 0.44704                             # 55 mph
    drag = 0.5 * si["environment_air_density"] * v ** 2 * si["vehicle_drag_coefficient"] * (si["vehicle_frontal_area"] + 1.0)
    rolling = si["vehicle_rolling_resistance_coefficient"] * m * g

    def force(theta):
        return rolling + m * g * math.sin(theta) + drag

    f_tow = force(math.atan(0.03))                                             # 3 %
    f_trip = force(si["requirements_average_grade"])
    energy = si["battery_mass"] * si["battery_specific_energy"]
    return f_tow, f_tow * v, si["drivetrain_efficiency"] * energy / f_trip


@pytest.fixture(scope="module")
def towing_book(tmp_path_factory):
    root = tmp_path_factory.mktemp("towing")
    y = _towing(root)
    x = root / "tow.xlsx"
    build_workbook(y, x)
    return y, x


def test_towing_demands_by_hand(towing_book):
    y, x = towing_book
    si = load(y).si
    v = named_values(x)
    force, power, distance = by_hand(si)
    assert v["towing_road_load"] == pytest.approx(force, rel=1e-9)
    assert v["towing_motor_power"] == pytest.approx(power / 1000, rel=1e-9)
    assert v["towing_battery_power"] == pytest.approx(power / si["drivetrain_efficiency"] / 1000, rel=1e-9)
    assert v["towing_range"] == pytest.approx(distance / 1000, rel=1e-9)
    assert v["req_status_towing_battery_power"] == ("PASS" if power / si["drivetrain_efficiency"]
                                                    <= si["battery_max_power"] else "FAIL")
    assert v["req_status_towing_range"] == ("PASS" if distance >= 50 * 1609.344 else "FAIL")
    # no continuous rating in the template: the motor-power row has no verdict
    assert "req_status_towing_motor_power" not in v


def test_a_towing_range_beyond_the_battery_fails(tmp_path):
    si = load(_towing(tmp_path, "probe")).si
    _, _, distance = by_hand(si)
    y = _towing(tmp_path, "far", range=f"{distance / 1609.344 * 1.01:.6f} mi")
    build_workbook(y, tmp_path / "far.xlsx")
    v = named_values(tmp_path / "far.xlsx")
    assert v["req_status_towing_range"] == "FAIL"


def test_towing_power_against_the_continuous_rating(tmp_path):
    si = load(_towing(tmp_path, "probe")).si
    _, power, _ = by_hand(si)
    for factor, verdict in ((0.99, "FAIL"), (1.01, "PASS")):
        y = _towing(tmp_path, f"rated{factor}", motor={"continuous_power": f"{power * factor / 1000:.6f} kW"})
        build_workbook(y, tmp_path / f"rated{factor}.xlsx")
        assert named_values(tmp_path / f"rated{factor}.xlsx")["req_status_towing_motor_power"] == verdict


def test_towing_round_trips_and_is_all_keys_or_none(towing_book, tmp_path):
    _, x = towing_book
    result = CliRunner().invoke(main, ["export", str(x)])
    assert result.exit_code == 0 and "trailer_mass: 3000 lb" in result.output, result.output
    data = template_data()
    data["requirements"]["towing"] = {"trailer_mass": "3000 lb"}
    y = write_yaml(tmp_path / "part.yaml", data)
    result = CliRunner().invoke(main, ["build", str(y), "-o", str(tmp_path / "part.xlsx")])
    assert result.exit_code == 2 and "requirements.towing" in result.output, result.output
    assert len(result.output.strip().splitlines()) == 1 and "Traceback" not in result.output


def test_a_towing_range_needs_the_range_model(tmp_path):
    data = template_data()
    data["requirements"]["towing"] = dict(TOWING)
    for key in ("range", "range_speed", "average_grade"):
        del data["requirements"][key]
    del data["battery"]["specific_energy"]
    data.pop("cycles", None)
    data["requirements"].pop("range_cycle", None)
    y = write_yaml(tmp_path / "dyn.yaml", data)
    result = CliRunner().invoke(main, ["build", str(y), "-o", str(tmp_path / "dyn.xlsx")])
    assert result.exit_code == 2 and "requirements.towing.range: needs the range model's inputs" in result.output
    assert len(result.output.strip().splitlines()) == 1 and not (tmp_path / "dyn.xlsx").exists()
