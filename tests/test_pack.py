"""A battery pack built from cells or modules: hand calculations, the paper's battery as a pack, bad input.

Every expected value is worked out by hand in the test from the datasheet of the pack below (96S40P of a
3 A*h cell), not read from the code.
"""

from __future__ import annotations

import copy
import math

import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.io.loader import loads
from evbook.model.pack import pack_rows
from evbook.model.pipeline import compute_models
from evbook.verify.diff import read_computed
from evbook.workbook.addresses import SHEET_INPUTS, SHEET_PACK
from vehicles import template_data, write_yaml

CELL = {"nominal_voltage": "3.6 V", "max_voltage": "4.2 V", "min_voltage": "2.5 V", "capacity": "3 Ah",
        "mass": "48 g", "continuous_current": "10 A", "peak_current": "20 A", "internal_resistance": "20 mohm",
        "price": 4}
PACK = {"series": 96, "parallel": 40, "usable_fraction": 0.8, "packaging_mass_fraction": 0.25, "cell": CELL,
        "charging": {"ac_power": "10 kW", "dc_power": "50 kW", "dc_voltage_min": "250 V",
                     "dc_voltage_max": "500 V", "efficiency": 0.9}}


def pack_vehicle(battery=None, studies=False, cycles=False, **drivetrain) -> dict:
    """The paper's F-150 with a pack from cells instead of battery.mass, specific_energy, max_power, voltage."""
    data = template_data()
    data["battery"] = copy.deepcopy(PACK if battery is None else battery)
    data["drivetrain"].update(drivetrain)
    if not studies:
        data.pop("studies")
    if not cycles:
        data.pop("cycles")
        data["requirements"].pop("range_cycle")
    return data


def load(data):
    return loads(yaml.safe_dump(data, sort_keys=False), source="pack.yaml")


def rows_of(data):
    inputs = load(data)
    m = compute_models(inputs)
    return inputs, m, {r.name: r.value for r in pack_rows(inputs, m.results, m.dynamic, m.cycles)}


@pytest.fixture(scope="module")
def hand():
    return rows_of(pack_vehicle())


def test_voltages_energy_and_mass_by_hand(hand):
    _, _, v = hand
    assert v["pack_cells"] == 96 * 40 == 3840
    assert v["pack_voltage_full"] == pytest.approx(96 * 4.2, rel=1e-15)        # 403.2 V
    assert v["pack_voltage_nominal"] == pytest.approx(345.6, rel=1e-15)        # 96 x 3.6 V
    assert v["pack_voltage_empty"] == pytest.approx(240.0, rel=1e-15)          # 96 x 2.5 V
    assert v["pack_capacity"] == pytest.approx(120 * 3600, rel=1e-15)          # 40 x 3 A*h = 120 A*h
    assert v["pack_energy_nominal"] == pytest.approx(41472 * 3600, rel=1e-15)  # 345.6 V x 120 A*h = 41.472 kWh
    assert v["pack_energy_usable"] == pytest.approx(33177.6 * 3600, rel=1e-15)  # x 0.8
    assert v["pack_mass"] == pytest.approx(230.4, rel=1e-15)                   # 3840 x 48 g x 1.25
    assert v["pack_price"] == 3840 * 4


def test_sag_and_peak_power_by_hand(hand):
    inputs, _, v = hand
    # R_pack = 96 x 0.02 / 40 = 0.048 ohm; the matched load 2.5 V / (2 x 0.02 ohm) = 62.5 A is above the 20 A
    # peak rating, so a cell gives 20 A: the pack 800 A, sagging 800 x 0.048 = 38.4 V from 240 V
    assert v["pack_resistance"] == pytest.approx(0.048, rel=1e-15)
    assert v["pack_peak_current"] == pytest.approx(800.0, rel=1e-15)
    assert v["pack_voltage_at_peak"] == pytest.approx(201.6, rel=1e-14)
    assert v["pack_peak_power"] == pytest.approx(161280.0, rel=1e-14)          # 800 A x 201.6 V
    # the models get the pack's battery: mass, usable energy per mass, peak power, nominal voltage
    si = inputs.si
    assert si["battery_mass"] == pytest.approx(230.4, rel=1e-15)
    assert si["battery_specific_energy"] == pytest.approx(33177.6 * 3600 / 230.4, rel=1e-14)   # 518.4 kJ/kg
    assert si["battery_max_power"] == pytest.approx(161280.0, rel=1e-14)
    assert si["battery_voltage"] == pytest.approx(345.6, rel=1e-15)


def test_currents_and_c_rates_by_hand(hand):
    _, m, v = hand
    p = m.results["cruise_battery_draw"]
    # P = I (240 V - 0.048 ohm I): I = (240 - sqrt(240^2 - 4 x 0.048 P)) / (2 x 0.048)
    i = (240 - math.sqrt(240 ** 2 - 4 * 0.048 * p)) / (2 * 0.048)
    assert v["pack_cruise_current"] == pytest.approx(i, rel=1e-12)
    assert v["pack_cruise_cell_current"] == pytest.approx(i / 40, rel=1e-12)
    assert v["pack_cruise_c_rate"] == pytest.approx(i / 40 / 3.0, rel=1e-12)     # per hour, Q = 3 A*h
    assert v["pack_cruise_status"] == ("PASS" if i / 40 <= 10 else "FAIL")
    p60 = m.dynamic.run.peak_battery_power
    i60 = (240 - math.sqrt(240 ** 2 - 4 * 0.048 * p60)) / (2 * 0.048)
    assert v["pack_zero_to_sixty_cell_current"] == pytest.approx(i60 / 40, rel=1e-12)
    assert v["pack_zero_to_sixty_status"] == ("PASS" if i60 / 40 <= 20 * (1 + 1e-9) else "FAIL")


def test_charge_times_by_hand(hand):
    _, _, v = hand
    usable_wh = 33177.6
    # 10 % to 80 %: 0.7 x 33.1776 kWh / (0.9 x 10 kW) = 2.58048 h; 0-100 %: 3.6864 h at 10 kW
    assert v["pack_charge_ac_10_80_time"] == pytest.approx(0.7 * usable_wh / (0.9 * 10000) * 3600, rel=1e-14)
    assert v["pack_charge_ac_0_100_time"] == pytest.approx(usable_wh / (0.9 * 10000) * 3600, rel=1e-14)
    assert v["pack_charge_dc_10_80_time"] == pytest.approx(0.7 * usable_wh / (0.9 * 50000) * 3600, rel=1e-14)
    # 240 V empty >= ... no: the charger's lowest voltage 250 V is above the empty pack's 240 V
    assert v["pack_dc_fast_status"] == "FAIL"


def test_dc_fast_charging_possible_when_the_window_covers_the_pack():
    battery = copy.deepcopy(PACK)
    battery["charging"]["dc_voltage_min"] = "200 V"
    _, _, v = rows_of(pack_vehicle(battery))
    assert v["pack_dc_fast_status"] == "PASS"           # 200 V <= 240 V and 403.2 V <= 500 V


def test_c_rates_instead_of_currents_give_the_same_pack(hand):
    cell = {k: v for k, v in CELL.items() if k not in ("continuous_current", "peak_current")}
    cell.update(continuous_c_rate=10 / 3, peak_c_rate=20 / 3)     # 10 A and 20 A of a 3 A*h cell
    battery = {**copy.deepcopy(PACK), "cell": cell}
    _, _, v = rows_of(pack_vehicle(battery))
    assert v["pack_peak_power"] == pytest.approx(161280.0, rel=1e-14)
    assert v["pack_cell_continuous_rating"] == pytest.approx(10.0, rel=1e-14)


def test_current_beyond_the_rating_is_a_fail_on_the_sheet_not_an_error():
    cell = {**CELL, "continuous_current": "5 A"}
    inputs, m, v = rows_of(pack_vehicle({**copy.deepcopy(PACK), "cell": cell}))
    # at least P / (240 V x 40 strings) per cell, without the sag: above the 5 A rating at ~69 kW
    assert m.results["cruise_battery_draw"] / (240 * 40) > 5
    assert v["pack_cruise_cell_current"] > 5 and v["pack_cruise_status"] == "FAIL"


def _names(path):
    c = read_computed(path)
    return {k: val for k, val in c.names.items()}


@pytest.mark.slow
def test_a_pack_equal_to_the_papers_battery_gives_every_output_within_1e_9(tmp_path):
    """100 modules in series of 3 V nominal, 2 V empty, 700 A peak, no resistance: 300 V, 140 kW
    (100 x 2 V x 700 A), 1000 lb (100 x 4.5359237 kg) and 0.5 MJ/kg x 1000 lb of usable energy."""
    paper = template_data()
    mass_lb_kg = 453.59237
    capacity_c = 0.5e6 * mass_lb_kg / 300.0                   # E = 300 V x Q
    battery = {"series": 100, "parallel": 1, "module": {
        "nominal_voltage": "3 V", "max_voltage": "3.5 V", "min_voltage": "2 V", "capacity": f"{capacity_c!r} C",
        "mass": f"{mass_lb_kg / 100!r} kg", "continuous_current": "700 A", "peak_current": "700 A"}}
    pack = copy.deepcopy(paper)
    pack["battery"] = battery
    for d in (paper, pack):
        d["studies"] = {"fig2": d["studies"]["fig2"]}         # the figures, without the trade-off studies
    a = write_yaml(tmp_path / "paper.yaml", paper)
    b = write_yaml(tmp_path / "pack.yaml", pack)
    for src in (a, b):
        r = CliRunner().invoke(main, ["build", str(src), "-o", str(src.with_suffix(".xlsx"))])
        assert r.exit_code == 0, r.output
    va, vb = _names(a.with_suffix(".xlsx")), _names(b.with_suffix(".xlsx"))
    compared = 0
    for key, x in va.items():
        if key not in vb or key.startswith("evbook_"):        # the build record names its source file
            continue
        y = vb[key]
        if isinstance(x.value, float) and not isinstance(x.value, bool):
            assert isinstance(y.value, float) and y.value == pytest.approx(x.value, rel=1e-9, abs=1e-9), key
            compared += 1
        else:
            assert x.value == y.value, key
    assert compared > 300
    # the outputs are all there: every name of the paper's workbook that is not an input
    inputs_of_paper = {k for k in va if k.startswith(("battery_", "vehicle_", "environment_", "drivetrain_",
                                                      "requirements_", "studies_", "motor_"))}
    missing = set(va) - set(vb) - inputs_of_paper
    assert not {k for k in missing if not k.startswith("evbook")}, sorted(missing)[:10]


# ---------------------------------------------------------------------------- bad input: one line, exit 2
BAD = [
    ({"cell": {**CELL, "nominal_voltage": "4.3 V"}}, "battery.cell.nominal_voltage",
     "min_voltage < nominal_voltage < max_voltage"),
    ({"cell": {**CELL, "min_voltage": "3.7 V"}}, "battery.cell.nominal_voltage", "min_voltage < nominal_voltage"),
    ({"series": 0}, "battery.series", "must be >= 1"),
    ({"parallel": 0}, "battery.parallel", "must be >= 1"),
    ({"parallel": 2.5}, "battery.parallel", "whole number"),
    ({"mass": "1000 lb"}, "battery.mass", "not both"),
    ({"max_power": "140 kW"}, "battery.max_power", "not both"),
    ({"cell": {**CELL, "capacity": "3 V"}}, "battery.cell.capacity", "not a charge"),
    ({"cell": {k: v for k, v in CELL.items() if k != "peak_current"}}, "battery.cell.peak_current",
     "peak_c_rate"),
    ({"cell": {**CELL, "peak_c_rate": 5}}, "battery.cell.peak_current", "not both"),
    ({"cell": {**CELL, "continuous_current": "30 A"}}, "battery.cell.continuous_current", "exceeds the peak"),
    ({"module": CELL}, "battery.module", "not both"),
    ({"cell": {**CELL, "voltage": "3 V"}}, "battery.cell.voltage", "unknown key"),
    ({"usable_fraction": 1.2}, "battery.usable_fraction", "(0, 1]"),
    ({"charging": {"dc_power": "50 kW", "efficiency": 0.9}}, "battery.charging.dc_voltage_min", "missing"),
    ({"charging": {"ac_power": "7 kW"}}, "battery.charging.efficiency", "missing"),
]


@pytest.mark.parametrize("change,key,words", BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_bad_pack_input_is_one_line_and_exit_2(tmp_path, change, key, words):
    battery = {**copy.deepcopy(PACK), **change}
    src = write_yaml(tmp_path / "bad.yaml", pack_vehicle(battery))
    out = tmp_path / "bad.xlsx"
    out.write_bytes(b"an existing file")
    r = CliRunner().invoke(main, ["build", str(src), "-o", str(out), "--force"])
    assert r.exit_code == 2, r.output
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and key in lines[0] and words in lines[0], r.output
    assert "Traceback" not in r.output and "Warning" not in r.output
    assert out.read_bytes() == b"an existing file"


def test_charging_without_a_pack_is_one_line(tmp_path):
    data = template_data()
    data["battery"]["charging"] = {"ac_power": "7 kW", "efficiency": 0.9}
    src = write_yaml(tmp_path / "bad.yaml", data)
    r = CliRunner().invoke(main, ["build", str(src), "-o", str(tmp_path / "x.xlsx")])
    assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1, r.output
    assert "battery.charging" in r.output and "needs a pack from cells" in r.output


def test_controller_window_needs_both_ends_and_a_pack(tmp_path):
    for data, key in ((pack_vehicle(controller_voltage_min="200 V"), "drivetrain.controller_voltage_max"),
                      ({**template_data(), "drivetrain": {**template_data()["drivetrain"],
                                                          "controller_voltage_min": "200 V",
                                                          "controller_voltage_max": "400 V"}},
                       "drivetrain.controller_voltage_min")):
        src = write_yaml(tmp_path / "bad.yaml", data)
        r = CliRunner().invoke(main, ["build", str(src), "-o", str(tmp_path / "x.xlsx")])
        assert r.exit_code == 2 and key in r.output and len(r.output.strip().splitlines()) == 1, r.output


def test_the_battery_sheet_defines_the_four_model_inputs_as_formulas(tmp_path):
    src = write_yaml(tmp_path / "p.yaml", pack_vehicle())
    out = tmp_path / "p.xlsx"
    assert CliRunner().invoke(main, ["build", str(src), "-o", str(out)]).exit_code == 0
    from openpyxl import load_workbook
    wb = load_workbook(out)
    for name, formula in (("battery_mass", "pack_mass"), ("battery_max_power", "pack_peak_power"),
                          ("battery_voltage", "pack_voltage_nominal")):
        sheet, ref = next(iter(wb.defined_names[name].destinations))
        assert sheet == SHEET_PACK
        assert formula in wb[sheet][ref.replace("$", "")].value
    sheet, _ = next(iter(wb.defined_names["battery_series"].destinations))
    assert sheet == SHEET_INPUTS


def test_a_pack_workbook_exports_and_reads_back_to_the_same_inputs(tmp_path):
    data = pack_vehicle()
    src = write_yaml(tmp_path / "p.yaml", data)
    book, back = tmp_path / "p.xlsx", tmp_path / "back.yaml"
    assert CliRunner().invoke(main, ["build", str(src), "-o", str(book)]).exit_code == 0
    assert CliRunner().invoke(main, ["export", str(book), "-o", str(back)]).exit_code == 0
    from evbook.api import load as load_file      # with what the pack sets (model.derived_inputs)
    from evbook.workbook.readback import read_inputs
    original = load_file(src)
    for again in (load_file(back), read_inputs(book)):
        assert again.si == original.si and again.pack_kind == "cell"
    assert "mass" not in yaml.safe_load(back.read_text())["battery"]       # the pack sets it


def test_a_drive_cycle_beyond_the_peak_rating_is_a_fail_on_the_sheet():
    """US06's peak wheel power / eta (about 186 kW for the F-150) is above this pack's 161.28 kW when empty."""
    inputs, m, v = rows_of(pack_vehicle(cycles=True))
    wheel = max(r.result.peak_power for r in m.cycles.rows)
    power = wheel / 0.75 + 300.0                                     # eta = 0.75, P_aux = 300 W (the template)
    assert v["pack_cycles_power"] == pytest.approx(power, rel=1e-12)
    assert power > 161280.0
    # above the matched-load power 240^2 / (4 x 0.048) = 300 kW the current would not exist; below it, the
    # current exceeds the 800 A at which the pack gives its 161.28 kW
    assert power < 240 ** 2 / (4 * 0.048)
    assert v["pack_cycles_cell_current"] > 20 and v["pack_cycles_status"] == "FAIL"


def test_the_summary_shows_the_packs_currents_not_the_papers_contradicting_them(template_books):
    """With a pack, the Summary's battery-current rows are the Pack sheet's (the empty pack with sag, against the
    cells' ratings) with the Pack sheet's verdicts: the Leaf-module F-150 fails its cruise current there (1.26 C
    against a 1 C continuous rating), so the Summary must not show a PASS for it."""
    from _xlsx import formulas_of, read_cells

    book = template_books["f150-leaf-modules"]
    cells = read_cells(book)
    summary = cells["Summary"]
    labels = {addr: v[0] for addr, v in summary.items() if addr != "_state" and addr.startswith("A")}
    assert not any(str(t).startswith("Battery current at the cruise speed") for t in labels.values())
    row = next(addr[1:] for addr, t in labels.items() if str(t).startswith("Cell current at the cruise speed"))
    sheet, ref = formulas_of(book)[2]["pack_cruise_status"].split("!")
    assert "pack_cruise_status" in summary[f"F{row}"][1]
    assert summary[f"F{row}"][0] == cells[sheet.strip("'")][ref.replace("$", "")][0] == "FAIL"
