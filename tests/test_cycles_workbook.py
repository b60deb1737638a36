"""The Cycles sheet: output names, live formulas under both engines, edits, trace following, bad input.

Expected values come from the independent fine-resampling quadrature of
``test_cycles.reference`` (own force code), from the provenance table, or
from a comparison written here; never from the module's own output.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import openpyxl
import pytest
from click.testing import CliRunner

from _lo import require_libreoffice
from evbook.cli import main as cli
from evbook.io import cycle_data
from evbook.io.loader import load
from _xlsx import named_values
from evbook.verify.engines import cached_values, defined_names, recalculate_libreoffice
from evbook.workbook.build import build_workbook
from _uno import start_uno_office
from test_cycles import readme_table, reference
from vehicles import variant, write_yaml

NAMES = ("udds", "hwfet", "us06", "wltc_3b")
SUFFIXES = ("distance", "wheel_energy_positive", "wheel_energy_negative", "battery_energy", "consumption", "range",
            "peak_power", "rms_torque", "trace_met")
UNITS = {"distance": "km", "wheel_energy_positive": "kWh", "wheel_energy_negative": "kWh", "battery_energy": "kWh",
         "consumption": "Wh/km", "range": "km", "peak_power": "kW", "rms_torque": "N*m", "trace_met": "TRUE/FALSE"}


@pytest.fixture(scope="module")
def f150_book(tmp_path_factory):
    root = tmp_path_factory.mktemp("cycles")
    y = write_yaml(root / "f150.yaml", variant())
    x = root / "f150.xlsx"
    build_workbook(y, x)
    return y, x


def expected_from_reference(si, name):
    c = cycle_data.load_bundled(name)
    m = si["vehicle_mass"] + si["battery_mass"]
    ref = reference(c.time, c.speed, m, si.get("vehicle_rotating_mass", 0.0), si["environment_gravity"],
                    si["vehicle_rolling_resistance_coefficient"], si["environment_air_density"],
                    si["vehicle_drag_coefficient"], si["vehicle_frontal_area"], si["drivetrain_efficiency"],
                    si["drivetrain_regen_fraction"], si["drivetrain_auxiliary_power"], sub=10)
    k = si["vehicle_wheel_radius"] / si["drivetrain_gear_ratio"]
    cons = ref["eb"] / ref["dist"]
    return {"distance": ref["dist"] / 1000, "wheel_energy_positive": ref["pos"] / 3.6e6,
            "wheel_energy_negative": ref["neg"] / 3.6e6, "battery_energy": ref["eb"] / 3.6e6,
            "consumption": cons / 3.6, "range": si["battery_specific_energy"] * si["battery_mass"] / cons / 1000,
            "peak_power": ref["peak"] / 1000, "rms_torque": ref["rms_force"] * k}


def test_template_lists_the_four_cycles_with_regen_aux_and_rotating_mass():
    inp = load(Path(__file__).resolve().parents[1] / "templates" / "f150.yaml")
    assert [c.name for c in inp.cycles] == list(NAMES)
    assert inp.si["drivetrain_regen_fraction"] > 0 and inp.si["drivetrain_auxiliary_power"] > 0
    assert "vehicle_rotating_mass" not in inp.si          # the paper's F-150: no rotating inertia (issue 12 option)
    assert inp.range_cycle == "udds"


def test_output_names_exist_with_units_and_agree_with_an_independent_integration(f150_book):
    y, x = f150_book
    si = load(y).si
    values = named_values(x)
    wb = openpyxl.load_workbook(x, data_only=True)
    units = {r[0].value: r[2].value for r in wb["Names"].iter_rows(min_row=7) if r[0].value}
    for name in NAMES:
        exp = expected_from_reference(si, name)
        for suffix in SUFFIXES:
            key = f"cycle_{name}_{suffix}"
            assert key in values, key
            assert units[key] == UNITS[suffix]
            if suffix == "trace_met":
                assert isinstance(values[key], bool)
                continue
            assert values[key] == pytest.approx(exp[suffix], rel=1e-3), key    # the 0.1 % bar
        assert values[f"cycle_{name}_wheel_energy_negative"] <= 0
        assert values[f"cycle_{name}_distance"] == pytest.approx(readme_table()[name][2], abs=0.5e-6)


def test_combined_and_range_requirement(f150_book):
    y, x = f150_book
    si = load(y).si
    v = named_values(x)
    combined = 0.55 * v["cycle_udds_consumption"] + 0.45 * v["cycle_hwfet_consumption"]
    assert v["cycle_combined_consumption"] == pytest.approx(combined, rel=1e-12)
    dse_wb_wh = si["battery_specific_energy"] * si["battery_mass"] / 3600
    assert v["cycle_combined_range"] == pytest.approx(dse_wb_wh / combined, rel=1e-12)
    required_km = si["requirements_range"] / 1000
    assert v["cycle_range_status"] == ("PASS" if v["cycle_udds_range"] >= required_km else "FAIL")


def test_formulas_engine_recomputes_the_cycles_sheet(built_books, f150_engine):
    """The template's four cycles, on the session's F-150 workbook (the template as f150_book builds it) and its
    formulas model."""
    x = built_books["f150"][1]
    cached = cached_values(x)
    cells = [c for c in f150_engine.computed if c[0] == "Cycles"]
    assert len(cells) > 100
    got = f150_engine.calculate(outputs=cells)         # stops once the Cycles sheet's cells are computed
    for c in cells:
        if isinstance(cached[c], float):
            assert got[c] == pytest.approx(cached[c], rel=1e-9, abs=1e-12), c
        else:
            assert got[c] == cached[c], c


def _value_cell(path, name):
    sheet, cell = defined_names(path)[name]
    row = int(cell.replace("$", "").lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    return sheet, f"C{row}"


@pytest.mark.libreoffice
def test_libreoffice_recomputes_and_an_edited_mass_moves_the_cycle_outputs(f150_book, tmp_path):
    """LibreOffice (a) recalculates the built book to 1e-9; (b) over UNO, typing a new vehicle mass moves every
    cycle output to the independent integration of the edited vehicle, and flags the trace following stale."""
    require_libreoffice()
    y, x = f150_book
    recalculated = recalculate_libreoffice([x], outdir=tmp_path / "lo")[x]
    cached = cached_values(x)
    for c in (c for c in recalculated if c[0] == "Cycles"):
        if isinstance(cached.get(c), float):
            assert recalculated[c] == pytest.approx(cached[c], rel=1e-9, abs=1e-12), c
    sheet, cell = _value_cell(x, "vehicle_mass")
    office = start_uno_office()            # skips (fails under CI=true) without python3-uno
    try:
        edited = office.save_as(x, tmp_path / "edited.xlsx", [(sheet, cell, 5000)])
    finally:
        office.close()
    before, after = named_values(x), named_values(edited)
    si = load(write_yaml(tmp_path / "e.yaml", variant(vehicle__mass="5000 lb"))).si
    for name in NAMES:
        exp = expected_from_reference(si, name)
        for suffix in SUFFIXES[1:-1]:
            key = f"cycle_{name}_{suffix}"
            assert after[key] != pytest.approx(before[key], rel=1e-6), key
            assert after[key] == pytest.approx(exp[suffix], rel=1e-3), key
        assert after[f"cycle_{name}_trace_status"] == "STALE"
    assert after["cycles_results_stale"] is True
    assert before["cycles_results_stale"] is False


@pytest.mark.slow
def test_weak_vehicle_misses_us06_and_the_sheet_says_where(tmp_path):
    y = write_yaml(tmp_path / "weak.yaml", variant(battery__max_power="45 kW"))
    x = tmp_path / "weak.xlsx"
    build_workbook(y, x)
    v = named_values(x)
    assert v["cycle_us06_trace_met"] is False
    assert v["cycle_us06_trace_status"] == "MISSED"
    assert v["cycle_us06_missed_steps"] > 10
    wb = openpyxl.load_workbook(x, data_only=True)
    texts = [r[1].value for r in wb["Cycles"].iter_rows() if r[0].value == "us06" and isinstance(r[1].value, str)]
    assert texts and texts[0].startswith("missed at ") and " s (battery" in texts[0]
    # an independent look: the wheel power demanded at the first reported stretch exceeds 45 kW x motor efficiency
    first = float(texts[0].split("missed at ")[1].split("-")[0])
    c = cycle_data.load_bundled("us06")
    si = load(y).si
    i = int(np.searchsorted(c.time, first))
    a = (c.speed[i + 1] - c.speed[i]) / (c.time[i + 1] - c.time[i])
    vmax = max(c.speed[i], c.speed[i + 1])
    m = si["vehicle_mass"] + si["battery_mass"]
    force = (m + si.get("vehicle_rotating_mass", 0.0)) * a + si["vehicle_rolling_resistance_coefficient"] * m * 9.80665 \
        + 0.5 * si["environment_air_density"] * si["vehicle_drag_coefficient"] * si["vehicle_frontal_area"] * vmax**2
    assert force * vmax > (45e3 - si["drivetrain_auxiliary_power"]) * 0.89


def test_no_cycles_no_sheet(tmp_path):
    y = write_yaml(tmp_path / "none.yaml", variant(cycles=None, requirements__range_cycle=None))
    x = tmp_path / "none.xlsx"
    build_workbook(y, x)
    assert "Cycles" not in openpyxl.load_workbook(x, read_only=True).sheetnames


def test_csv_cycle_next_to_the_yaml_file_and_rebuild_from_the_workbook(tmp_path):
    (tmp_path / "route.csv").write_text("time [min], speed [km/h]\n0, 0\n1, 60\n3, 60\n4, 0\n")
    y = write_yaml(tmp_path / "r.yaml", variant(cycles=["udds", "route.csv"], requirements__range_cycle="route"))
    x = tmp_path / "r.xlsx"
    build_workbook(y, x)
    v = named_values(x)
    # 0->60 km/h in 60 s, 120 s at 60 km/h, 60 s to rest: 0.5 + 2 + 0.5 km
    assert v["cycle_route_distance"] == pytest.approx(3.0, rel=1e-12)
    (tmp_path / "route.csv").unlink()               # the rebuild reads the trace from the workbook
    x2 = tmp_path / "r2.xlsx"
    build_workbook(None, x2, from_book=x)
    v2 = named_values(x2)
    assert v2["cycle_range_status"] == v["cycle_range_status"]
    for k in ("cycle_route_distance", "cycle_route_battery_energy", "cycle_udds_range"):
        # the trace goes through the xlsx cells, which keep 16 significant digits (16.666666666666668 km/h/3.6)
        assert v2[k] == pytest.approx(v[k], rel=1e-14)


def test_check_of_an_unedited_workbook_with_a_csv_cycle_names_no_input_and_reads_no_file(tmp_path, monkeypatch):
    """The build record holds the CSV's trace, as the Cycles sheet does: nothing was typed differently, and the
    check compares with the trace the build used wherever it runs (here from a folder without the file, and
    with the file since changed)."""
    from evbook.verify.check import check_workbook

    (tmp_path / "route.csv").write_text("time [min], speed [km/h]\n0, 0\n1, 60\n3, 60\n4, 0\n")
    y = write_yaml(tmp_path / "r.yaml", variant(cycles=["udds", "route.csv"]))
    x = tmp_path / "r.xlsx"
    build_workbook(y, x)
    (tmp_path / "route.csv").write_text("time [min], speed [km/h]\n0, 0\n1, 90\n3, 90\n4, 0\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    report = check_workbook(x)
    assert report.typed == [] and report.ok and report.notes == [], report.text()


@pytest.mark.parametrize("changes,message", [
    (dict(cycles=["udds", "ftp75"]), r"cycles\[1\]: unknown cycle 'ftp75'; bundled cycles: udds, hwfet, us06, wltc_3b"),
    (dict(cycles=["missing.csv"]), r"cycles\[0\]: .*missing.csv: cycle file not found"),
    (dict(cycles="udds"), r"cycles: must be a list"),
    (dict(cycles=["udds", "udds"]), r"cycles\[1\]: cycle id 'udds' appears twice"),
    (dict(requirements__range_cycle="us06", cycles=["udds"]), r"requirements.range_cycle: must be one of the cycles"),
    (dict(drivetrain__regen_fraction=1.5), r"drivetrain.regen_fraction: 1.5 is out of range"),
    (dict(drivetrain__auxiliary_power="-5 W"), r"drivetrain.auxiliary_power: -5 W is out of range"),
    (dict(vehicle__rotating_mass="30 kW"), r"vehicle.rotating_mass: unit 'kW' is a power, not a mass"),
])
def test_bad_cycle_input_one_line_exit_2_nothing_written(tmp_path, changes, message):
    import re

    y = write_yaml(tmp_path / "bad.yaml", variant(**changes))
    out = tmp_path / "bad.xlsx"
    result = CliRunner().invoke(cli, ["build", str(y), "-o", str(out)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and re.search(message, lines[0]), result.output
    assert not out.exists()


def test_bad_csv_through_the_cli(tmp_path):
    (tmp_path / "neg.csv").write_text("time [s], speed [mph]\n0, 0\n1, -3\n")
    y = write_yaml(tmp_path / "bad.yaml", variant(cycles=["neg.csv"], requirements__range_cycle=None))
    result = CliRunner().invoke(cli, ["build", str(y), "-o", str(tmp_path / "b.xlsx")])
    assert result.exit_code == 2
    assert "row 3: speed -3 is negative" in result.output and len(result.output.strip().splitlines()) == 1


def test_export_keeps_the_cycles(f150_book, tmp_path):
    _, x = f150_book
    out = tmp_path / "back.yaml"
    result = CliRunner().invoke(cli, ["export", str(x), "-o", str(out)])
    assert result.exit_code == 0, result.output
    back = load(out)
    assert [c.name for c in back.cycles] == list(NAMES)
    assert back.range_cycle == "udds"
    assert back.si["drivetrain_regen_fraction"] == load(f150_book[0]).si["drivetrain_regen_fraction"]


@pytest.mark.slow
def test_check_reports_stale_trace_following_after_an_edit(f150_book, tmp_path):
    """An edited auxiliary power moves the live cycle formulas (no finding) but makes the trace following stale."""
    from evbook.verify.check import check_workbook

    _, x = f150_book
    edited = tmp_path / "aux.xlsx"
    shutil.copy(x, edited)
    sheet, cell = _value_cell(x, "drivetrain_auxiliary_power")
    wb = openpyxl.load_workbook(edited)
    wb[sheet][cell].value = 900
    wb.save(edited)
    report = check_workbook(edited)
    # the edit is named as typed, and the Python-computed trace following is reported stale (issue 8's report)
    assert [t.key for t in report.typed] == ["drivetrain.auxiliary_power"]
    assert report.stale is not None and report.stale.cells >= 1
    assert "build --from" in report.stale.command
    # the live cycle results follow the edit: no python/cached mismatch on the Cycles sheet's formulas
    assert not [f for f in report.findings if f.kind == "python" and "Cycles!" in f.where]
