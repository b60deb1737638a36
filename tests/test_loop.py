"""Closing the loop: check, rebuild from an edited workbook, export, nothing lost."""

from __future__ import annotations

import hashlib
import re
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import openpyxl
import pytest
from click.testing import CliRunner

from _lo import require_libreoffice
from evbook.io import loader as inputs_mod
from evbook.cli import main
from evbook.verify.engines import defined_names
from evbook.io.export import to_data
from vehicles import TEMPLATE, variant, write_yaml


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture
def book(template_book):
    return template_book


def _row(path, name):
    sheet, ref = defined_names(path)[name]
    return sheet, int(ref.split(":")[0].lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))


def edit(path, changes, dest=None):
    """Edit cells with openpyxl as an engineer's tool would: {(sheet, cell): value}."""
    dest = dest or path
    wb = openpyxl.load_workbook(path)
    for (sheet, cell), value in changes.items():
        wb[sheet][cell].value = value
    wb.save(dest)
    return dest


# ------------------------------------------------------------------ check
def test_check_fresh_build_ok(book):
    result = run("check", book)
    assert result.exit_code == 0, result.output
    assert "OK:" in result.output


def test_check_catches_a_corrupted_cached_value(book, tmp_path):
    sheet, row = _row(book, "cruise_wheel_power")
    bad = tmp_path / "corrupt.xlsx"
    sheet_index = openpyxl.load_workbook(book).sheetnames.index(sheet) + 1
    member = f"xl/worksheets/sheet{sheet_index}.xml"
    with zipfile.ZipFile(book) as zin, zipfile.ZipFile(bad, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if info.filename == member:
                text = data.decode()
                text, n = re.subn(rf'(<c r="D{row}"[^>]*><f>[^<]*</f><v>)[^<]*(</v>)', r"\g<1>12345\g<2>", text)
                assert n == 1
                data = text.encode()
            zout.writestr(info, data)
    result = run("check", bad)
    assert result.exit_code == 1
    assert f"cached value: cruise_wheel_power ({sheet}!D{row})" in result.output
    assert "cached 12345" in result.output


def test_check_catches_a_formula_replaced_by_a_constant(book):
    sheet, row = _row(book, "cruise_drag_force")
    edit(book, {(sheet, f"D{row}"): 1000.0})
    result = run("check", book)
    assert result.exit_code == 1
    assert f"overwritten formula: cruise_drag_force ({sheet}!D{row})" in result.output


@pytest.mark.slow
def test_check_catches_text_in_an_input_cell(book):
    sheet, row = _row(book, "battery_mass")
    edit(book, {(sheet, f"C{row}"): "heavy"})
    result = run("check", book)
    assert result.exit_code == 1
    assert f"invalid input: {sheet}!C{row}: battery.mass" in result.output


def test_check_catches_a_deleted_defined_name(book):
    wb = openpyxl.load_workbook(book)
    del wb.defined_names["range_trip_energy"]
    wb.save(book)
    result = run("check", book)
    assert result.exit_code == 1
    assert "defined name: range_trip_energy: missing or broken" in result.output


@pytest.mark.slow
def test_check_reports_stale_dynamic_results(book):
    sheet, row = _row(book, "battery_mass")
    edit(book, {(sheet, f"C{row}"): 1200})
    result = run("check", book)
    assert result.exit_code == 1
    assert "battery.mass  1000 lb → 1200 lb  (Inputs!C25)" in result.output
    assert "stale:" in result.output and "zero_to_sixty_time" in result.output
    assert "evbook build --from" in result.output


@pytest.mark.parametrize("content", [b"not a workbook", b"PK\x03\x04 broken zip"])
def test_check_unreadable_exit_2(tmp_path, content):
    bad = tmp_path / "bad.xlsx"
    bad.write_bytes(content)
    result = run("check", bad)
    assert result.exit_code == 2
    assert len(result.output.strip().splitlines()) == 1 and "Traceback" not in result.output


def test_check_missing_file_exit_2(tmp_path):
    assert run("check", tmp_path / "nope.xlsx").exit_code == 2


@pytest.mark.libreoffice
def test_check_with_libreoffice_on_fresh_and_edited_books(book, tmp_path):
    require_libreoffice()
    result = run("check", book, "--engine", "libreoffice")
    assert result.exit_code == 0, result.output
    # an edited copy of a steady-state input only (not one the 0-60 run uses): still consistent
    sheet, row = _row(book, "requirements_range")
    edited = edit(book, {(sheet, f"C{row}"): 150}, dest=tmp_path / "edited.xlsx")
    result = run("check", edited, "--engine", "libreoffice")
    assert result.exit_code == 0, result.output
    assert "requirements.range  100 mi → 150 mi" in result.output      # named, but nothing is stale
    assert "no cached value" in result.output      # openpyxl drops cached values on save


# ------------------------------------------------------------------ rebuild and export
@pytest.mark.slow
def test_rebuild_from_an_edited_workbook(book, tmp_path):
    sheet, row = _row(book, "battery_mass")
    edit(book, {(sheet, f"C{row}"): 1200, (sheet, f"D{row}"): "lb"})
    new = tmp_path / "rebuilt.xlsx"
    result = run("build", "--from", book, "-o", new)
    assert result.exit_code == 0, result.output
    # the same numbers as a build from the YAML with 1200 lb
    ref = tmp_path / "ref.xlsx"
    assert run("build", write_yaml(tmp_path / "v.yaml", variant(battery__mass="1200 lb")), "-o", ref).exit_code == 0
    wa, wb_ = (openpyxl.load_workbook(p, data_only=True) for p in (new, ref))
    dn = defined_names(ref)
    for name in ("cruise_motor_power", "range_max_distance", "zero_to_sixty_time", "peak_battery_power"):
        sheet_, cell = dn[name]
        assert wa[sheet_][cell].value == pytest.approx(wb_[sheet_][cell].value, rel=1e-12), name
    # values and units as typed
    wb = openpyxl.load_workbook(new)
    assert wb[sheet][f"C{row}"].value == 1200 and wb[sheet][f"D{row}"].value == "lb"
    assert run("check", new).exit_code == 0


def test_rebuild_keeps_an_edited_unit(book, tmp_path):
    sheet, row = _row(book, "battery_mass")
    edit(book, {(sheet, f"C{row}"): 500, (sheet, f"D{row}"): "kg"})
    new = tmp_path / "rebuilt.xlsx"
    assert run("build", "--from", book, "-o", new).exit_code == 0
    wv = openpyxl.load_workbook(new, data_only=True)
    assert wv[sheet][f"D{row}"].value == "kg"
    assert wv[sheet][f"E{row}"].value == 500.0


def test_yaml_workbook_yaml_round_trip(book, tmp_path):
    out = tmp_path / "back.yaml"
    result = run("export", book, "-o", out)
    assert result.exit_code == 0, result.output
    original, back = inputs_mod.load(TEMPLATE), inputs_mod.load(out)
    assert to_data(back) == to_data(original)
    assert [(i.name, i.value, i.unit) for i in back.all_items()] == \
        [(i.name, i.value, i.unit) for i in original.all_items()]
    assert back.motor == original.motor


def test_rebuild_with_motor_table_edit(book, tmp_path):
    sheet, ref = defined_names(book)["motor_torque"]
    first = int(ref.split(":")[0].lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    edit(book, {(sheet, f"D{first + 1}"): 330})
    out = tmp_path / "back.yaml"
    assert run("export", book, "-o", out).exit_code == 0
    assert inputs_mod.load(out).motor.rows[1] == (1000.0, 330.0, 0.85)


# ------------------------------------------------------------------ nothing lost
def test_refuses_to_overwrite_an_edited_workbook(book):
    sheet, row = _row(book, "battery_mass")
    edit(book, {(sheet, f"C{row}"): 1200})
    before = sha(book)
    result = run("build", TEMPLATE, "-o", book)
    assert result.exit_code != 0
    assert "battery.mass" in result.output and "--force" in result.output
    assert sha(book) == before


def test_force_keeps_a_backup(book):
    sheet, row = _row(book, "battery_mass")
    edit(book, {(sheet, f"C{row}"): 1200})
    before = sha(book)
    result = run("build", TEMPLATE, "-o", book, "--force")
    assert result.exit_code == 0, result.output
    backup = book.with_name("f150.backup.xlsx")
    assert sha(backup) == before
    assert sha(book) != before


def test_same_inputs_rebuild_in_place(book):
    before = sha(book)
    assert run("build", TEMPLATE, "-o", book).exit_code == 0
    assert sha(book) == before            # same inputs, same bytes


def test_foreign_file_is_not_replaced(tmp_path):
    other = tmp_path / "notes.xlsx"
    other.write_bytes(b"my own file")
    result = run("build", TEMPLATE, "-o", other)
    assert result.exit_code != 0 and other.read_bytes() == b"my own file"


@pytest.mark.slow
def test_killed_mid_write_leaves_the_old_file_intact(tmp_path):
    out = tmp_path / "book.xlsx"
    assert run("build", TEMPLATE, "-o", out).exit_code == 0
    before = sha(out)
    other = write_yaml(tmp_path / "other.yaml", variant(battery__mass="1300 lb"))
    # tests/slow_build.py: the write pauses 0.3 s at every stage (a hook set by the test, not in evbook)
    slow = [sys.executable, str(Path(__file__).with_name("slow_build.py")), "0.3"]
    proc = subprocess.Popen([*slow, "build", str(other), "-o", str(out), "--force"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and not list(tmp_path.glob(".book.xlsx.tmp-*")):
        time.sleep(0.02)
    tmp_files = list(tmp_path.glob(".book.xlsx.tmp-*"))
    assert tmp_files, "the build never started writing"
    time.sleep(0.2)                              # inside the chunked write
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert sha(out) == before


def test_a_report_lists_fifty_problems_and_counts_the_rest_by_kind():
    """1,000 formulas that follow one invalid input: the report lists the first 50 (the cause among them) and
    one line counting the other 950 by kind, not a thousand lines."""
    from evbook.verify.check import CheckReport, Finding

    findings = [Finding("invalid input", "battery.mass", "not one cell")]
    findings += [Finding("error", f"LiveRun!B{r}", "evaluates to #VALUE!") for r in range(300)]
    findings += [Finding("cached value", f"Summary!B{r}", "cached 1, xleval gives 'n/a'") for r in range(699)]
    lines = CheckReport(Path("x.xlsx"), "xleval", 1e-9, findings=findings).text().splitlines()
    assert lines[1] == "  1000 problems:"
    assert lines[2] == "    invalid input: battery.mass: not one cell"
    assert len(lines) == 2 + 50 + 1
    assert lines[-1] == "    ... and 950 more (699 cached value, 251 error)"
