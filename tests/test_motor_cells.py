"""Datasheet motors, motors per axle and acceleration targets as input cells of the Inputs sheet.

Every value of these blocks is a yellow input row (value and unit as typed, the SI value under its
defined name), read back by ``build --from``, ``check``, ``diff`` and ``export`` like any other input.
The expected values below are the templates' typed values converted by hand.
"""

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
from evbook.workbook.addresses import REQUIREMENTS, letter
from evbook.workbook.readback import read_inputs
from evbook.workbook.book_file import name_ref, open_workbook

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = {name: ROOT / "templates" / f"{name}.yaml" for name in ("bolt_ev", "ioniq5_awd", "env200_van")}
RPM = 2 * math.pi / 60          # rad/s per rpm
KMH = 1 / 3.6                   # m/s per km/h
MPH = 0.44704                   # m/s per mph (exact)


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def data(name):
    return yaml.safe_load(TEMPLATES[name].read_text())


def write(path, d):
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def books(tmp_path_factory):
    root = tmp_path_factory.mktemp("motorcells")
    out = {}
    for name, src in TEMPLATES.items():
        out[name] = root / f"{name}.xlsx"
        res = run("build", src, "-o", out[name])
        assert res.exit_code == 0, res.output
    return out


def row_of(wb, name):
    """(SI value, value as typed, unit as typed, SI unit) of the input row whose SI cell is ``name``."""
    sheet, col, row, _ = name_ref(wb, name)
    ws = wb[sheet]
    assert (sheet, col) == ("Inputs", "E"), name
    return ws[f"E{row}"].value, ws[f"C{row}"].value, ws[f"D{row}"].value, ws[f"F{row}"].value


# (name, SI value, typed value, typed unit, SI unit), from the templates' text
EXPECTED = {
    "bolt_ev": [
        ("motor_peak_torque", 360.0, 360, "N*m", "N*m"),
        ("motor_peak_power", 150e3, 150, "kW", "W"),
        ("motor_max_speed", 8810 * RPM, 8810, "rpm", "rad/s"),
        ("motor_efficiency", 0.92, 0.92, "", "-"),
        ("acceleration_0mph_60mph_from", 0.0, 0, "mph", "m/s"),
        ("acceleration_0mph_60mph_to", 60 * MPH, 60, "mph", "m/s"),
        ("acceleration_0mph_60mph_target", 6.5, 6.5, "s", "s"),
        ("acceleration_0kmh_100kmh_to", 100 * KMH, 100, "km/h", "m/s"),
        ("acceleration_0kmh_100kmh_target", 7.5, 7.5, "s", "s"),
        ("acceleration_50mph_70mph_from", 50 * MPH, 50, "mph", "m/s"),
        ("acceleration_50mph_70mph_target", 4.0, 4, "s", "s"),
    ],
    "ioniq5_awd": [
        ("front_motor_peak_torque", 255.0, 255, "N*m", "N*m"),
        ("front_motor_peak_power", 74e3, 74, "kW", "W"),
        ("front_motor_max_speed", 15000 * RPM, 15000, "rpm", "rad/s"),
        ("front_motor_efficiency", 0.92, 0.92, "", "-"),
        ("rear_motor_peak_torque", 350.0, 350, "N*m", "N*m"),
        ("rear_motor_peak_power", 165e3, 165, "kW", "W"),
        ("rear_motor_max_speed", 15000 * RPM, 15000, "rpm", "rad/s"),
        ("rear_motor_efficiency", 0.94, 0.94, "", "-"),
        ("acceleration_0kmh_100kmh_target", 5.2, 5.2, "s", "s"),
        ("acceleration_80kmh_120kmh_from", 80 * KMH, 80, "km/h", "m/s"),
        ("acceleration_80kmh_120kmh_to", 120 * KMH, 120, "km/h", "m/s"),
        ("acceleration_80kmh_120kmh_target", 3.5, 3.5, "s", "s"),
    ],
    "env200_van": [
        ("motor_peak_torque", 254.0, 254, "N*m", "N*m"),
        ("motor_peak_power", 80e3, 80, "kW", "W"),
        ("motor_max_speed", 10390 * RPM, 10390, "rpm", "rad/s"),
        ("motor_efficiency", 0.9, 0.9, "", "-"),
        ("acceleration_0kmh_100kmh_target", 14.0, 14, "s", "s"),
    ],
}


@pytest.mark.parametrize("name", sorted(TEMPLATES))
def test_block_values_are_named_input_cells_in_si(books, name):
    wb = openpyxl.load_workbook(books[name], data_only=True)
    inp = load(TEMPLATES[name])
    for defined, si, typed, unit, si_unit in EXPECTED[name]:
        got_si, got_typed, got_unit, got_si_unit = row_of(wb, defined)
        # 1e-15: the SI cell caches the loader's float product of the typed number and the unit's factor
        assert got_si == pytest.approx(si, rel=1e-15, abs=0), defined
        assert (got_typed, got_unit or "", got_si_unit) == (typed, unit, si_unit), defined
        assert inp.si[defined] == pytest.approx(si, rel=1e-15, abs=0), defined
    assert "powertrain_spec" not in wb.defined_names


def test_the_items_agree_with_the_motors_the_physics_reads():
    inp = load(TEMPLATES["ioniq5_awd"])
    for axle in ("front", "rear"):
        m = inp.motors[axle]
        assert (m.peak_torque, m.peak_power, m.max_speed, m.efficiency) == tuple(
            inp.si[f"{axle}_motor_{k}"] for k in ("peak_torque", "peak_power", "max_speed", "efficiency"))
    assert [t.within for t in inp.acceleration] == [5.2, 3.5]
    assert inp.uses_powertrain and inp.acceleration_given


def test_input_cells_carry_validation_and_a_check(books):
    wb = openpyxl.load_workbook(books["ioniq5_awd"])
    sheet, _, row, _ = name_ref(wb, "front_motor_efficiency")
    ranges = [str(dv.sqref) for dv in wb[sheet].data_validations.dataValidation]
    assert f"C{row}" in ranges
    checks = [c.value for c in wb["Checks"]["A"] if isinstance(c.value, str)]
    assert "Input front_motor.peak_power is valid" in checks
    assert "Input requirements.acceleration[1].within is valid" in checks


def _edit(src, dst, name, value, col="C"):
    """Type ``value`` into the row of ``name`` with openpyxl (no recalculation) and save as ``dst``."""
    wb = openpyxl.load_workbook(src)
    sheet, _, row, _ = name_ref(wb, name)
    wb[sheet][f"{col}{row}"] = value
    wb.save(dst)
    return dst, f"{sheet}!{col}{row}"


@pytest.mark.parametrize("name, value, words", [
    ("front_motor_peak_power", "lots", "front_motor.peak_power: 'lots kW' is not"),
    ("front_motor_max_speed", 1000, "front_motor.max_speed: must exceed the base speed peak_power / peak_torque "
                                    "(2771.2 rpm)"),
    ("rear_motor_efficiency", 1.2, "rear_motor.efficiency: 1.2 is out of range: must be in (0, 1]"),
    ("acceleration_80kmh_120kmh_target", -1, "requirements.acceleration[1].within: -1 s is out of range"),
])
def test_a_bad_edit_is_one_line_naming_the_cell_exit_2(books, tmp_path, name, value, words):
    book, cell = _edit(books["ioniq5_awd"], tmp_path / "bad.xlsx", name, value)
    for args in (("build", "--from", book, "-o", tmp_path / "out.xlsx"), ("export", book, "-o", tmp_path / "x.yaml")):
        res = run(*args)
        assert res.exit_code == 2, res.output
        err = res.output.strip().splitlines()
        assert len(err) == 1 and f"bad.xlsx:{cell}: {words}" in err[0], res.output
    res = run("check", book)
    assert res.exit_code == 1 and f"invalid input: {cell}: {words}" in res.output, res.output


def test_a_max_speed_below_the_base_speed_fails_its_live_check(books, tmp_path):
    # 74 kW / 255 N*m = 290.2 rad/s = 2771 rpm: 1000 rpm is below it
    book, _ = _edit(books["ioniq5_awd"], tmp_path / "slow.xlsx", "front_motor_max_speed", 1000)
    res = run("check", book)
    assert "check FALSE" in res.output and "front_motor: max_speed above the base speed" in res.output, res.output


def _status(wb, time_name):
    """The PASS/FAIL cell of an acceleration target (the row of its simulated time)."""
    sheet, _, row, _ = name_ref(wb, time_name)
    return wb[sheet][f"{letter(REQUIREMENTS.status)}{row}"].value


@pytest.mark.slow
def test_an_edited_target_flips_its_verdict_after_build_from(books, tmp_path):
    # the Bolt's simulated 0-60 mph is about 7.0 s (FAIL at 6.5 s) and 0-100 km/h about 7.4 s (PASS at 7.5 s)
    wb = openpyxl.load_workbook(books["bolt_ev"], data_only=True)
    assert _status(wb, "acceleration_0mph_60mph_time") == "FAIL"
    assert _status(wb, "acceleration_0kmh_100kmh_time") == "PASS"
    book, _ = _edit(books["bolt_ev"], tmp_path / "e1.xlsx", "acceleration_0mph_60mph_target", 7.5)
    book, _ = _edit(book, tmp_path / "e2.xlsx", "acceleration_0kmh_100kmh_target", 7)
    res = run("check", book)
    assert res.exit_code == 1
    assert "requirements.acceleration[0].within  6.5 s → 7.5 s" in res.output
    assert "requirements.acceleration[1].within  7.5 s → 7 s" in res.output and "stale" in res.output
    rebuilt = tmp_path / "rebuilt.xlsx"
    assert run("build", "--from", book, "-o", rebuilt).exit_code == 0
    wb = openpyxl.load_workbook(rebuilt, data_only=True)
    assert _status(wb, "acceleration_0mph_60mph_time") == "PASS"
    assert _status(wb, "acceleration_0kmh_100kmh_time") == "FAIL"
    assert row_of(wb, "acceleration_0mph_60mph_target")[0] == 7.5
    assert run("check", rebuilt).exit_code == 0
    # the same workbook as the YAML with those targets typed
    d = data("bolt_ev")
    d["requirements"]["acceleration"][0]["within"] = "7.5 s"
    d["requirements"]["acceleration"][1]["within"] = "7 s"
    ref = tmp_path / "ref.xlsx"
    assert run("build", write(tmp_path / "t.yaml", d), "-o", ref).exit_code == 0
    res = run("diff", ref, rebuilt)
    assert res.exit_code == 0, res.output


def _awd_with_gears():
    d = data("ioniq5_awd")
    d["front_motor"].update(gear_ratio=9.5, gear_efficiency=0.96)
    d["rear_motor"]["gear_ratio"] = 11.2
    return d


def test_per_axle_gears_load_as_inputs():
    inp = from_data(_awd_with_gears())
    assert inp.si["front_motor_gear_ratio"] == 9.5 and inp.si["front_motor_gear_efficiency"] == 0.96
    assert inp.si["rear_motor_gear_ratio"] == 11.2 and "rear_motor_gear_efficiency" not in inp.si
    assert inp.items["front_motor_gear_ratio"].field.key == "front_motor.gear_ratio"
    plain = load(TEMPLATES["ioniq5_awd"])
    assert "front_motor_gear_ratio" not in plain.si          # absent: the physics falls back to drivetrain


@pytest.mark.slow
def test_per_axle_gears_are_cells_and_round_trip(tmp_path):
    src = write(tmp_path / "gears.yaml", _awd_with_gears())
    book = tmp_path / "gears.xlsx"
    res = run("build", src, "-o", book)
    assert res.exit_code == 0, res.output
    wb = openpyxl.load_workbook(book, data_only=True)
    assert row_of(wb, "front_motor_gear_ratio") == (9.5, 9.5, "", "-")
    assert row_of(wb, "front_motor_gear_efficiency") == (0.96, 0.96, "", "-")
    assert row_of(wb, "rear_motor_gear_ratio") == (11.2, 11.2, "", "-")
    assert "rear_motor_gear_efficiency" not in wb.defined_names
    # export writes them back into the axle blocks; the file loads to the same inputs
    exported = tmp_path / "back.yaml"
    assert run("export", book, "-o", exported).exit_code == 0
    back = yaml.safe_load(exported.read_text())
    assert back["front_motor"]["gear_ratio"] == 9.5 and back["rear_motor"]["gear_ratio"] == 11.2
    assert load(exported).si == load(src).si
    # an edit of a per-axle ratio is an ordinary input edit: named, stale, carried by build --from
    edited, cell = _edit(book, tmp_path / "edited.xlsx", "rear_motor_gear_ratio", 12)
    res = run("check", edited)
    assert res.exit_code == 1 and f"rear_motor.gear_ratio  11.2 → 12  ({cell})" in res.output, res.output
    assert "stale" in res.output
    rebuilt = tmp_path / "rebuilt.xlsx"
    assert run("build", "--from", edited, "-o", rebuilt).exit_code == 0
    assert read_inputs(rebuilt).si["rear_motor_gear_ratio"] == 12
    # the same workbook as the YAML with 12 typed, and not that of the file's 11.2: the run reads the cell
    d = _awd_with_gears()
    d["rear_motor"]["gear_ratio"] = 12
    ref = tmp_path / "ref.xlsx"
    assert run("build", write(tmp_path / "g12.yaml", d), "-o", ref).exit_code == 0
    res = run("diff", ref, rebuilt)
    assert res.exit_code == 0, res.output
    res = run("diff", book, rebuilt)
    assert res.exit_code == 1 and "zero_to_sixty_time" in res.output, res.output


@pytest.mark.parametrize("change, key, words", [
    (lambda d: d["front_motor"].update(gear_ration=9), "front_motor.gear_ration", "did you mean 'gear_ratio'"),
    (lambda d: d["front_motor"].update(gear_ratio=0), "front_motor.gear_ratio", "must be positive"),
    (lambda d: d["rear_motor"].update(gear_efficiency=1.1), "rear_motor.gear_efficiency", "must be in (0, 1]"),
])
def test_bad_per_axle_gear_keys_are_one_line(change, key, words):
    d = data("ioniq5_awd")
    change(d)
    with pytest.raises(InputError) as exc:
        from_data(d)
    text = str(exc.value)
    assert key in text and words in text and "\n" not in text


def test_a_gear_key_without_driven_axle_all_is_one_line():
    d = data("bolt_ev")
    d["motor"]["gear_ratio"] = 7.5
    with pytest.raises(InputError) as exc:
        from_data(d)
    text = str(exc.value)
    assert "motor.gear_ratio" in text and "driven_axle: all" in text and "drivetrain.gear_ratio" in text
    assert "\n" not in text


def test_a_motors_list_reads_into_the_front_and_rear_cells(tmp_path):
    d = data("ioniq5_awd")
    d["motors"] = [{"axle": "rear", **d.pop("rear_motor")}, {"axle": "front", **d.pop("front_motor")}]
    listed = from_data(d)
    plain = load(TEMPLATES["ioniq5_awd"])
    assert listed.motors == plain.motors and listed.si == plain.si
    d["motors"][1]["peak_power"] = "-3 kW"
    with pytest.raises(InputError, match=r"motors\[1\]\.peak_power"):
        from_data(d)


@pytest.mark.slow
def test_an_efficiency_table_is_two_named_columns_and_round_trips(tmp_path):
    d = data("env200_van")
    d["motor"]["efficiency"] = [["0 rpm", 0.85], ["6000 rpm", 0.94], ["10390 rpm", 0.9]]
    src = write(tmp_path / "van.yaml", d)
    book = tmp_path / "van.xlsx"
    assert run("build", src, "-o", book).exit_code == 0
    wb = open_workbook(book)
    sheet, col, first, last = name_ref(wb, "motor_efficiency_speed")
    assert (sheet, col, last - first) == ("Inputs", "E", 2)
    assert name_ref(wb, "motor_efficiency")[1:] == ("G", first, last)
    ws = openpyxl.load_workbook(book, data_only=True)["Inputs"]
    assert [ws[f"E{r}"].value for r in range(first, last + 1)] == pytest.approx([0, 6000 * RPM, 10390 * RPM],
                                                                                 rel=1e-15)
    assert [(ws[f"C{r}"].value, ws[f"D{r}"].value, ws[f"G{r}"].value) for r in range(first, last + 1)] == [
        (0, "rpm", 0.85), (6000, "rpm", 0.94), (10390, "rpm", 0.9)]
    assert load(src).motors == read_inputs(book).motors
    edited, _ = _edit(book, tmp_path / "edited.xlsx", "motor_efficiency", 0.92, col="G")   # the first row
    res = run("check", edited)
    assert res.exit_code == 1 and "motor.efficiency[0]" in res.output and "stale" in res.output, res.output
    bad, _ = _edit(book, tmp_path / "bad.xlsx", "motor_efficiency", 1.5, col="G")
    res = run("build", "--from", bad, "-o", tmp_path / "o.xlsx")
    assert res.exit_code == 2 and "motor.efficiency[0]" in res.output and "(0, 1]" in res.output


def test_a_table_motor_on_an_axle_is_a_motor_table(tmp_path):
    d = data("ioniq5_awd")
    d["front_motor"] = {"description": "table front motor", "speed_unit": "rpm", "torque_unit": "N*m",
                        "curve": [[0, 255, 0.9], [2770, 255, 0.92], [15000, 47, 0.9]], "gear_ratio": 9.5}
    src = write(tmp_path / "tab.yaml", d)
    book = tmp_path / "tab.xlsx"
    res = run("build", src, "-o", book)
    assert res.exit_code == 0, res.output
    wb = open_workbook(book)
    for n in ("front_motor_speed", "front_motor_torque", "front_motor_efficiency", "rear_motor_peak_power",
              "front_motor_gear_ratio", "front_motor_description"):
        assert name_ref(wb, n) is not None, n
    assert "motor_speed" not in wb.defined_names
    assert read_inputs(book).motors == load(src).motors
    sheet, _, first, _ = name_ref(wb, "front_motor_torque")
    edited = tmp_path / "edited.xlsx"
    w2 = openpyxl.load_workbook(book)
    w2[sheet][f"D{first + 1}"] = 300
    w2.save(edited)
    res = run("check", edited)
    assert res.exit_code == 1 and "front_motor.curve[1]" in res.output and "stale" in res.output, res.output


@pytest.fixture(scope="module")
def lo_saves(books, tmp_path_factory):
    """LibreOffice saves (typed over UNO, recalculated): the Ioniq's front motor at 90 kW, the Bolt's 0-60
    target at 7.5 s."""
    from _uno import start_uno_office

    root = tmp_path_factory.mktemp("motorcells-lo")
    jobs = {"ioniq_90kw": (books["ioniq5_awd"], "front_motor_peak_power", 90),
            "bolt_target": (books["bolt_ev"], "acceleration_0mph_60mph_target", 7.5)}
    office = start_uno_office()
    out = {}
    try:
        for key, (src, name, value) in jobs.items():
            sheet, _, row, _ = name_ref(open_workbook(src), name)
            out[key] = office.save_as(src, root / f"{key}.xlsx", [(sheet, f"C{row}", value)])
    finally:
        office.close()
    return out


@pytest.mark.libreoffice
def test_libreoffice_edit_of_a_datasheet_power_is_named_stale_and_rebuilt(lo_saves, books, tmp_path):
    book = lo_saves["ioniq_90kw"]
    wb = openpyxl.load_workbook(book, data_only=True)
    assert wb["Dynamic"][name_ref(wb, "dynamic_results_stale")[1] + str(name_ref(wb, "dynamic_results_stale")[2])
                         ].value is True                     # LibreOffice recalculated the flag
    assert row_of(wb, "front_motor_peak_power")[0] == 90e3  # the SI cell follows the edit live
    res = run("check", book)
    assert res.exit_code == 1, res.output
    assert "front_motor.peak_power  74 kW → 90 kW" in res.output
    assert "stale" in res.output and "zero_to_sixty_time" in res.output and "problem" not in res.output
    diff = run("diff", books["ioniq5_awd"], book)
    assert diff.exit_code == 1 and "front_motor.peak_power  74 kW → 90 kW" in diff.output
    # build --from gives the workbook of the YAML with 90 kW typed
    rebuilt, ref = tmp_path / "rebuilt.xlsx", tmp_path / "ref.xlsx"
    assert run("build", "--from", book, "-o", rebuilt).exit_code == 0
    d = data("ioniq5_awd")
    d["front_motor"]["peak_power"] = "90 kW"
    assert run("build", write(tmp_path / "v.yaml", d), "-o", ref).exit_code == 0
    res = run("diff", ref, rebuilt)
    assert res.exit_code == 0, res.output
    assert run("check", rebuilt).exit_code == 0
    # export carries the edit: the file loads to the inputs of the YAML with 90 kW
    exported = tmp_path / "back.yaml"
    assert run("export", book, "-o", exported).exit_code == 0
    assert load(exported).si == load(tmp_path / "v.yaml").si
    assert load(exported).motors == load(tmp_path / "v.yaml").motors


@pytest.mark.libreoffice
def test_libreoffice_edit_of_a_target_flips_the_live_verdict(lo_saves):
    book = lo_saves["bolt_target"]
    wb = openpyxl.load_workbook(book, data_only=True)
    assert _status(wb, "acceleration_0mph_60mph_time") == "PASS"      # 7.04 s within 7.5 s, live
    res = run("check", book)
    assert res.exit_code == 1 and "requirements.acceleration[0].within  6.5 s → 7.5 s" in res.output, res.output
    assert "stale" in res.output and "problem" not in res.output


def test_an_older_workbook_with_the_blocks_as_text_still_reads_back(books, tmp_path):
    """Older evbook kept these blocks as JSON text in one cell named powertrain_spec (no input cells)."""
    import json

    from openpyxl.workbook.defined_name import DefinedName

    wb = openpyxl.load_workbook(books["ioniq5_awd"])
    for name in [n for n in wb.defined_names if n.startswith(("front_motor_", "rear_motor_", "acceleration_"))
                 and name_ref(wb, n)[0] == "Inputs"]:
        del wb.defined_names[name]
    d = data("ioniq5_awd")
    spec = {"front_motor": d["front_motor"], "rear_motor": d["rear_motor"],
            "acceleration": d["requirements"]["acceleration"]}
    wb["Requirements"]["E200"] = json.dumps(spec, sort_keys=True)
    wb.defined_names["powertrain_spec"] = DefinedName("powertrain_spec", attr_text="'Requirements'!$E$200")
    older = tmp_path / "older.xlsx"
    wb.save(older)
    back, typed = read_inputs(older), load(TEMPLATES["ioniq5_awd"])
    assert back.motors == typed.motors and back.acceleration == typed.acceleration and back.si == typed.si
